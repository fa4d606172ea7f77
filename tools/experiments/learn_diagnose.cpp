// SPDX-License-Identifier: GPL-3.0-or-later
// Diagnostics of ReCoAl lifetime learning (docs/learning.md, "Why the reward barely moves"): runs the same
// OLPOMDP session as `recolab-cli learn` and prints, per episode, what the learner did to the weights, and,
// with --fd, compares the direction OLPOMDP moves the weights in with the true gradient of the episode's
// return (central finite differences). Built with the tree (so it keeps compiling), not installed:
// build/tools/experiments/learn-diagnose.
//
// Usage: learn-diagnose ROBOT.json [--ffn SEED] [--save OUT.json] [--alpha A] [--beta B] [--episodes N]
//                       [--seconds S] [--goal X,Y] [--arena NAME] [--seed S] [--fd H] [--every K]
//                       [--method thesis|stochastic] [--sigma S] [--baseline-steps T] [--fd-episodes N]
//   --ffn SEED  replace the robot's brain by a random feed-forward brain for its body (seeded), e.g. to give
//               RoboGen's walking starfish the chapter 5 controller; --save writes that robot.
//   --fd H      at the starting weights: ∇J by central differences (step H) of the episode return J(θ)
//               (α = 0 episodes), the OLPOMDP episode direction d = Σ_t r_t z_t, their cosine, and J after
//               steps along ∇J/|∇J| — what a correct gradient step could gain. J is always the return of the
//               deterministic policy (no exploration noise). With --method stochastic the direction is
//               d = Σ_t (r_t − b_t) z_t summed over --fd-episodes N (default 20) α = 0 episodes, each with
//               its own exploration noise: an estimate of the gradient of the noise-smoothed return.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/learning/olpomdp.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

using namespace recolab;

namespace {

struct EpisodeStats {
  double reward = 0, meanR = 0, minR = 0, maxR = 0;
  double zMax = 0, zMeanAbs = 0;  // eligibility trace
  double stepMax = 0;             // largest |α r z_k| in one step
  double netChange = 0;           // ‖θ_end − θ_start‖∞ over the episode
  double pathLength = 0;          // Σ_t ‖α r z‖₂ over the episode
  double saturated = 0;           // fraction of (step, output) with y < 0.02 or y > 0.98
  double slope = 0;               // mean g y (1 − y) over outputs and steps
  double outputStd = 0;           // mean over outputs of the temporal std of y
  double hiddenSat = 0;           // fraction of (step, sigmoid hidden) saturated
};

EpisodeStats runEpisode(learning::LearningSession& s, int ep, Eigen::VectorXd* direction) {
  EpisodeStats st;
  s.beginEpisode(ep);
  const brain::Network& net = s.learner().network();
  const int nIn = net.inputCount(), nHid = net.hiddenCount(), nOut = net.outputCount();
  const Eigen::VectorXd theta0 = s.learner().theta();
  Eigen::VectorXd prev = theta0;
  std::vector<double> sum(nOut, 0.0), sum2(nOut, 0.0);
  int steps = 0, hidCount = 0;
  double zSum = 0;
  st.minR = 1e300;
  st.maxR = -1e300;
  if (direction) direction->setZero(s.learner().parameterCount());
  while (s.step()) {
    const double r = s.lastReward();
    st.minR = std::min(st.minR, r);
    st.maxR = std::max(st.maxR, r);
    const Eigen::VectorXd& z = s.learner().trace();
    const Eigen::VectorXd& th = s.learner().theta();
    st.zMax = std::max(st.zMax, z.cwiseAbs().maxCoeff());
    zSum += z.cwiseAbs().mean();
    st.stepMax = std::max(st.stepMax, (th - prev).cwiseAbs().maxCoeff());
    st.pathLength += (th - prev).norm();
    prev = th;
    if (direction) *direction += r * z;
    const Eigen::VectorXd& y = net.activations();
    for (int k = 0; k < nOut; ++k) {
      const double v = y[nIn + nHid + k];
      sum[k] += v;
      sum2[k] += v * v;
      if (v < 0.02 || v > 0.98) st.saturated += 1;
      st.slope += net.gain()[nIn + nHid + k] * v * (1 - v);
    }
    for (int j = nIn; j < nIn + nHid; ++j) {
      if (net.isOscillator(j)) continue;
      ++hidCount;
      if (y[j] < 0.02 || y[j] > 0.98) st.hiddenSat += 1;
    }
    ++steps;
  }
  st.reward = s.episodeReward();
  st.meanR = st.reward / std::max(steps, 1);
  st.zMeanAbs = zSum / std::max(steps, 1);
  st.netChange = (s.learner().theta() - theta0).cwiseAbs().maxCoeff();
  st.saturated /= std::max(1, steps * nOut);
  st.slope /= std::max(1, steps * nOut);
  st.hiddenSat /= std::max(1, hidCount);
  for (int k = 0; k < nOut; ++k) {
    const double m = sum[k] / steps;
    st.outputStd += std::sqrt(std::max(0.0, sum2[k] / steps - m * m)) / nOut;
  }
  return st;
}

double episodeReturn(sim::Simulation& sim, const robot::Robot& robot, const Eigen::VectorXd& theta,
                     const arena::Goal& goal, learning::LearningConfig cfg, std::uint64_t seed) {
  learning::OlpomdpLearner tmp(robot.brain, 0.0, cfg.beta);
  tmp.setTheta(theta);
  cfg.alpha = 0.0;
  cfg.method = "thesis";  // J of the deterministic policy μ(θ)
  learning::LearningSession s(sim, tmp.learnedBrain(), &robot.body, goal, cfg, seed);
  s.beginEpisode(0);
  return s.finishEpisode();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: see the head of tools/learn-diagnose.cpp\n");
    return 2;
  }
  std::string robotFile = argv[1], arenaName = "thesis-obstacles", save;
  long ffn = -1;
  double gx = 1.4, gy = -1.4, fd = 0;
  int every = 1, fdEpisodes = 20;
  long seed = 1;
  learning::LearningConfig cfg;
  cfg.enabled = true;
  cfg.episodes = 10;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--ffn")
      ffn = std::atol(v.c_str());
    else if (a == "--save")
      save = v;
    else if (a == "--alpha")
      cfg.alpha = std::atof(v.c_str());
    else if (a == "--beta")
      cfg.beta = std::atof(v.c_str());
    else if (a == "--episodes")
      cfg.episodes = std::atoi(v.c_str());
    else if (a == "--seconds")
      cfg.episodeSeconds = std::atof(v.c_str());
    else if (a == "--goal")
      std::sscanf(v.c_str(), "%lf,%lf", &gx, &gy);
    else if (a == "--arena")
      arenaName = v;
    else if (a == "--seed")
      seed = std::atol(v.c_str());
    else if (a == "--fd")
      fd = std::atof(v.c_str());
    else if (a == "--every")
      every = std::max(1, std::atoi(v.c_str()));
    else if (a == "--method")
      cfg.method = v;
    else if (a == "--sigma")
      cfg.explorationSigma = std::atof(v.c_str());
    else if (a == "--baseline-steps")
      cfg.baselineSteps = std::max(1, std::atoi(v.c_str()));
    else if (a == "--fd-episodes")
      fdEpisodes = std::max(1, std::atoi(v.c_str()));
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  robot::Robot robot = robot::loadRobot(robotFile);
  if (ffn >= 0) {
    Rng rng(static_cast<std::uint64_t>(ffn));
    robot.brain = brain::randomBrain(brain::BrainKind::FeedForward, robot.body, rng, {});
    robot.name += "-ffn";
  }
  if (!save.empty()) robot::saveRobot(save, robot);
  const arena::Arena arena = arena::loadArena(resolveData(arenaName, "arenas", ".json"));
  arena::Goal goal;
  goal.name = "goal";
  goal.x = gx;
  goal.y = gy;
  sim::Simulation sim(robot, arena, sim::SimConfig{});

  learning::LearningSession session(sim, robot.brain, &robot.body, goal, cfg,
                                    static_cast<std::uint64_t>(seed));
  const Eigen::VectorXd theta0 = session.learner().theta();
  std::printf(
      "# robot %s  kind %s  K=%d  motors %d  |theta0|inf %.3f  |theta0|2 %.3f  alpha %g  beta %g  method %s"
      "  sigma %g  tau %d\n",
      robot.name.c_str(), brain::kindName(robot.brain.kind), session.learner().parameterCount(),
      sim.motorCount(), theta0.cwiseAbs().maxCoeff(), theta0.norm(), cfg.alpha, cfg.beta, cfg.method.c_str(),
      cfg.explorationSigma, cfg.baselineSteps);

  if (fd > 0) {
    const int K = session.learner().parameterCount();
    const double j0 = episodeReturn(sim, robot, theta0, goal, cfg, seed);
    Eigen::VectorXd grad(K);
    for (int k = 0; k < K; ++k) {
      Eigen::VectorXd tp = theta0, tm = theta0;
      tp[k] += fd;
      tm[k] -= fd;
      grad[k] =
          (episodeReturn(sim, robot, tp, goal, cfg, seed) - episodeReturn(sim, robot, tm, goal, cfg, seed)) /
          (2 * fd);
    }
    // The OLPOMDP direction at θ0: one α = 0 episode, d = Σ r_t z_t, and the same with r_t − mean r.
    learning::LearningConfig c0 = cfg;
    c0.alpha = 0.0;
    learning::LearningSession s0(sim, robot.brain, &robot.body, goal, c0, static_cast<std::uint64_t>(seed));
    Eigen::VectorXd d = Eigen::VectorXd::Zero(K), zsum = Eigen::VectorXd::Zero(K);
    int n = 0;
    double rsum = 0;
    const int dEpisodes = cfg.method == "stochastic" ? fdEpisodes : 1;
    for (int e = 0; e < dEpisodes; ++e) {
      s0.beginEpisode(e);
      while (s0.step()) {
        d += s0.learner().lastAdvantage() * s0.learner().trace();  // thesis: r z; stochastic: (r − b) z
        zsum += s0.learner().trace();
        ++n;
      }
      rsum += s0.episodeReward();
    }
    if (dEpisodes > 1) std::printf("fd: direction from %d %s episodes\n", dEpisodes, cfg.method.c_str());
    const double rbar = rsum / n;
    const Eigen::VectorXd dc = d - rbar * zsum;
    auto cosine = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return a.dot(b) / std::max(1e-300, a.norm() * b.norm());
    };
    std::printf("fd: J(theta0) %.4f  |gradJ|2 %.4g  |gradJ|inf %.4g  (h = %g)\n", j0, grad.norm(),
                grad.cwiseAbs().maxCoeff(), fd);
    std::printf(
        "fd: OLPOMDP direction d = sum r z: |d|2 %.4g; cos(d, gradJ) %+.3f; "
        "cos(d - rbar sum z, gradJ) %+.3f; cos(-sum z, d) %+.3f\n",
        d.norm(), cosine(d, grad), cosine(dc, grad), cosine(-zsum, d));
    // Sign agreement per weight.
    int agree = 0;
    for (int k = 0; k < K; ++k) agree += (d[k] * grad[k] > 0);
    std::printf("fd: weights where sign(d) == sign(gradJ): %d of %d\n", agree, K);
    for (double eta : {0.1, 0.3, 1.0, 3.0}) {
      const Eigen::VectorXd t1 = theta0 + eta * grad / grad.norm();
      const Eigen::VectorXd t2 = theta0 + eta * d / d.norm();
      std::printf("fd: step %.1f along gradJ: J %.4f (%+.4f);  along d: J %.4f (%+.4f)\n", eta,
                  episodeReturn(sim, robot, t1, goal, cfg, seed),
                  episodeReturn(sim, robot, t1, goal, cfg, seed) - j0,
                  episodeReturn(sim, robot, t2, goal, cfg, seed),
                  episodeReturn(sim, robot, t2, goal, cfg, seed) - j0);
    }
  }

  std::printf("%5s %10s %8s %8s %9s %9s %9s %9s %9s %6s %6s %6s %6s %9s\n", "ep", "reward", "r/step", "rspan",
              "zmax", "z|mean|", "dWstep", "dWepis", "path", "sat", "slope", "ystd", "hsat", "drift");
  for (int ep = 0; ep < cfg.episodes; ++ep) {
    const EpisodeStats st = runEpisode(session, ep, nullptr);
    if (!session.valid()) {
      std::printf("invalid: %s\n", session.invalidReason().c_str());
      break;
    }
    if (ep % every == 0 || ep == cfg.episodes - 1) {
      std::printf("%5d %10.3f %8.4f %8.4f %9.3g %9.3g %9.3g %9.3g %9.3g %6.3f %6.3f %6.3f %6.3f %9.3g\n", ep,
                  st.reward, st.meanR, st.maxR - st.minR, st.zMax, st.zMeanAbs, st.stepMax, st.netChange,
                  st.pathLength, st.saturated, st.slope, st.outputStd, st.hiddenSat,
                  (session.learner().theta() - theta0).norm());
    }
  }
  std::printf("# |theta|inf at end %.3f\n", session.learner().theta().cwiseAbs().maxCoeff());
  return 0;
}

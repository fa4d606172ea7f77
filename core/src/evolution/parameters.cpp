// SPDX-License-Identifier: GPL-3.0-or-later
// The experiment's parameter table (what each field means, its range and when it applies), the lookups over
// it, the cost of a run and the parameters reference. The checks the table drives are in
// parameter_checks.cpp.

#include "recolab/evolution/parameters.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <sstream>

#include "evolution/parameter_checks.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/evolution/evaluate.hpp"
#include "recolab/fitness/fitness.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/learning/reward.hpp"

namespace recolab::evolution {

namespace {

using detail::kIntMax;

constexpr double kInf = std::numeric_limits<double>::infinity();

ValueRange closed(double lo, double hi) {
  return {lo, hi, false, false};
}
ValueRange atLeast(double lo) {
  return {lo, kInf, false, false};
}
const ValueRange kProbability = closed(0.0, 1.0);

// --- When a field applies -------------------------------------------------------------------------------

std::string noLearning(const Experiment& e) {
  return e.learning.enabled ? "" : "applies only with lifetime learning on (/learning/enabled)";
}
std::string notStochastic(const Experiment& e) {
  if (!e.learning.enabled) return noLearning(e);
  return learning::isStochastic(e.learning.method) ? "" : "applies only to the learning method 'stochastic'";
}
std::string bodiesFixed(const Experiment& e) {
  return e.ea.evolveBody ? "" : "bodies are not evolved (/ea/evolveBody is off)";
}
std::string notRecurrent(const Experiment& e) {
  return e.brain.kind == brain::BrainKind::Recurrent
             ? ""
             : "applies only to recurrent brains (the feed-forward brain's hidden layer is fixed)";
}
// The fitness whose terms are computed: nsga2's base, else the fitness itself.
const std::string& scoredFitness(const Experiment& e) {
  return fitness::scoredFitnessName(e.fitness);
}
std::string notFitness(const Experiment& e, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (scoredFitness(e) == n) return "";
  std::string list;
  for (const char* n : names) list += (list.empty() ? "'" : " or '") + std::string(n) + "'";
  return "applies only to the fitness " + list + " (here '" + scoredFitness(e) + "')";
}
std::string notRecolabEngine(const Experiment& e) {
  return e.sim.engine == sim::Engine::Recolab ? "" : "applies only to the recolab engine (/sim/engine)";
}
std::string notRobogenBody(const Experiment& e) {
  return e.body.model == body::BodyModel::Robogen ? "" : "applies only to RoboGen bodies (/body/model)";
}

// What the reference says of when a field applies, and the rule itself.
struct Applies {
  const char* when = "";
  std::string (*why)(const Experiment&) = nullptr;
};
std::string notNsga2(const Experiment& e) {
  return fitness::isMultiObjective(e.fitness) ? "" : "applies only to the fitness 'nsga2'";
}
std::string notGoalFitness(const Experiment& e) {
  return notFitness(e, {"goal"});
}
std::string noGoal(const Experiment& e) {
  return fitness::needsGoal(e.fitness) || !e.goal.empty()
             ? ""
             : "applies only with a goal (A* plans only towards one)";
}
std::string notAstar(const Experiment& e) {
  return notFitness(e, {"astar"});
}
std::string notAstarFamily(const Experiment& e) {
  return notFitness(e, {"astar", "astar-replan"});
}
std::string notReplan(const Experiment& e) {
  return notFitness(e, {"astar-replan"});
}
std::string notSwept(const Experiment& e) {
  return e.sim.engine == sim::Engine::Bullet || e.sim.jointSolver == sim::JointSolver::Sweeps
             ? ""
             : "applies only to swept hinges (jointSolver 'sweeps', or the bullet engine)";
}
std::string notRecolabEngineRobogen(const Experiment& e) {
  const std::string why = notRecolabEngine(e);
  return why.empty() ? notRobogenBody(e) : why;
}
std::string notArticulatedRobogen(const Experiment& e) {
  std::string why = notRecolabEngineRobogen(e);
  if (!why.empty()) return why;
  return e.sim.jointSolver == sim::JointSolver::Articulated ? ""
                                                            : "applies only to jointSolver 'articulated'";
}
std::string notBulletRobogen(const Experiment& e) {
  if (e.sim.engine != sim::Engine::Bullet) return "applies only to the bullet engine (/sim/engine)";
  return notRobogenBody(e);
}
const Applies kAlways{};
const Applies kLearning{"with lifetime learning on", noLearning};
const Applies kStochastic{"with learning method stochastic", notStochastic};
const Applies kBodiesEvolve{"with evolveBody on", bodiesFixed};
const Applies kRecurrent{"with brain kind recurrent", notRecurrent};
const Applies kNsga2{"with fitness nsga2", notNsga2};
const Applies kGoalFitness{"with fitness goal (or nsga2 over it)", notGoalFitness};
const Applies kWithGoal{"with a goal (every fitness but distance, or a goal given)", noGoal};
const Applies kAstar{"with fitness astar (or nsga2 over it)", notAstar};
const Applies kAstarFamily{"with fitness astar or astar-replan (or nsga2 over them)", notAstarFamily};
const Applies kReplan{"with fitness astar-replan (or nsga2 over it)", notReplan};
const Applies kRecolabEngine{"on the recolab engine", notRecolabEngine};
const Applies kSwept{"with jointSolver sweeps, or on the bullet engine", notSwept};
const Applies kRecolabEngineRobogen{"on the recolab engine, with RoboGen bodies", notRecolabEngineRobogen};
const Applies kArticulatedRobogen{"on the recolab engine's articulated solver, with RoboGen bodies",
                                  notArticulatedRobogen};
const Applies kBulletRobogen{"on the bullet engine, with RoboGen bodies", notBulletRobogen};
const Applies kRobogenBody{"with RoboGen bodies", notRobogenBody};

// --- The table ------------------------------------------------------------------------------------------

Parameter entry(const char* pointer, const char* group, ParameterKind kind, const char* label,
                const char* unit, std::optional<ValueRange> range, const std::string& meaning,
                const Applies& applies = kAlways, const char* rule = "",
                std::vector<std::string> choices = {}) {
  Parameter p;
  p.pointer = pointer;
  p.group = group;
  p.kind = kind;
  p.label = label;
  p.unit = unit;
  p.range = range;
  p.meaning = meaning;
  p.applies = applies.when;
  p.inapplicable = applies.why;
  p.rule = rule;
  p.choices = std::move(choices);
  return p;
}

std::vector<Parameter> buildTable() {
  using K = ParameterKind;
  const auto none = std::nullopt;
  // The fitness choices, what each rewards, and those that can be NSGA-II's base: from the registry.
  const auto& fitnessRegistry = fitness::fitnessRegistry();
  const std::vector<std::string> fitnesses = fitnessRegistry.names();
  const std::vector<std::string> bases =
      fitnessRegistry.names([](const fitness::FitnessInfo& f) { return !f.multiObjective; });
  std::string fitnessMeaning;
  for (const auto& f : fitnessRegistry.entries())
    fitnessMeaning += (fitnessMeaning.empty() ? "" : "; ") + f.name + ": " + f.summary;
  fitnessMeaning += ".";
  return {
      // The experiment itself.
      entry("/name", "general", K::Text, "Experiment name", "", none,
            "Names the experiment in run databases, reports and the window title."),
      entry("/seed", "general", K::Integer, "Run seed", "", atLeast(0),
            "Seeds every random choice of the run: the same seed and parameters give the same run."),
      entry("/arenaFile", "general", K::Text, "Arena", "", none,
            "The arena's name (a shipped arena such as open, thesis-obstacles or maze) or file; the arena "
            "itself is stored in the experiment."),
      entry("/arena", "general", K::Object, "Arena layout", "", none,
            "The arena inline: size, walls, obstacles, start, goals and lights (edited in the Arena view)."),
      entry("/goal", "general", K::Text, "Goal", "", none,
            "A goal of the arena by name, or X,Y in metres; the goal-based fitnesses need one.", kAlways,
            "needed by every fitness but distance; inside the arena, outside obstacles, reachable by A*"),
      entry("/seedRobots", "general", K::List, "Seed robots", "", none,
            "Robot files put into the first population in place of random robots.", kAlways,
            "at most mu; each loads, fits the body constraints and has the experiment's brain kind"),

      // Evolution.
      entry("/ea/mu", "ea", K::Integer, "Population μ", "robots", closed(1, kIntMax),
            "How many robots survive each generation."),
      entry("/ea/lambda", "ea", K::Integer, "Children λ", "robots", closed(1, kIntMax),
            "How many children are made and evaluated each generation.", kAlways,
            "at least mu with the comma strategy"),
      entry("/ea/strategy", "ea", K::Choice, "Strategy", "", none,
            "plus: (μ+λ), parents compete with their children; comma: (μ,λ), only the children survive.",
            kAlways, "", {"plus", "comma"}),
      entry("/ea/generations", "ea", K::Integer, "Generations", "", closed(0, kIntMax),
            "How many generations of children follow the initial population."),
      entry("/ea/evolveBody", "ea", K::Bool, "Evolve bodies", "", none,
            "On: bodies and brains evolve together; off: only the brains, the initial bodies stay."),
      entry("/ea/crossoverProbability", "ea", K::Real, "Crossover probability", "", kProbability,
            "Chance that a child's body is a crossover of two parents' before it is mutated.", kBodiesEvolve),

      // Body.
      entry("/body/model", "body", K::Choice, "Body model", "", none,
            "How bodies are built: RoboGen's build (robogen) or ReCoLab's earlier one (recolab-r3).", kAlways,
            "", currentWords(body::kBodyModelWords)),
      entry("/body/minParts", "body", K::Integer, "Initial parts, min", "parts", closed(0, kIntMax),
            "The fewest parts a random initial body gets (RoboGen's numInitialParts).", kAlways,
            "at least 1 when the count includes the core; with the core, at most the part limit"),
      entry("/body/maxParts", "body", K::Integer, "Initial parts, max", "parts", none,
            "The most parts a random initial body gets.", kAlways, "at least minParts"),
      entry("/body/initialPartsIncludeCore", "body", K::Bool, "Initial parts count the core", "", none,
            "On: minParts and maxParts count the core too, as ReCoLab 0.2.0 and earlier did; off: the parts "
            "besides the core, as RoboGen counts them."),
      entry("/body/constraints/maxParts", "body", K::Integer, "Part limit", "parts", closed(0, kIntMax),
            "Bodies with more parts (core included) are refused; 0 sets no limit."),
      entry("/body/constraints/maxMotors", "body", K::Integer, "Motor limit", "motors", closed(0, kIntMax),
            "Bodies with more motors are refused (an Arduino Leonardo drives 8)."),
      entry("/body/constraints/maxSensors", "body", K::Integer, "Sensor limit", "sensors", closed(0, kIntMax),
            "Bodies with more sensor parts are refused (an Arduino Leonardo reads 3)."),
      entry("/body/constraints/checkOverlap", "body", K::Bool, "Refuse self-intersecting bodies", "", none,
            "On: bodies whose parts intersect are refused."),
      entry("/body/mutation/nodeInsertion", "body", K::Real, "Node insertion", "probability", kProbability,
            "Chance per child that a random part is added.", kBodiesEvolve),
      entry("/body/mutation/nodeRemoval", "body", K::Real, "Node removal", "probability", kProbability,
            "Chance per child that one part is removed, its children kept.", kBodiesEvolve),
      entry("/body/mutation/subtreeRemoval", "body", K::Real, "Subtree removal", "probability", kProbability,
            "Chance per child that a part and everything attached to it is removed.", kBodiesEvolve),
      entry("/body/mutation/subtreeDuplication", "body", K::Real, "Subtree duplication", "probability",
            kProbability, "Chance per child that a branch is copied to a free slot.", kBodiesEvolve),
      entry("/body/mutation/subtreeSwap", "body", K::Real, "Subtree swap", "probability", kProbability,
            "Chance per child that two branches trade places.", kBodiesEvolve),
      entry("/body/mutation/parameterModification", "body", K::Real, "Parameter modification", "probability",
            kProbability, "Chance per child that a part's parameters (lengths, angles) change.",
            kBodiesEvolve),
      entry("/body/mutation/parameterSigma", "body", K::Real, "Parameter σ", "normalised", closed(0, 1),
            "Gaussian σ of a parameter change, on parameters scaled to [0, 1].", kBodiesEvolve),
      entry("/body/mutation/maxAttempts", "body", K::Integer, "Attempts per operator", "", closed(1, 100000),
            "How often an operator is retried when its result breaks the constraints before it gives up.",
            kBodiesEvolve),

      // Brain.
      entry("/brain/kind", "brain", K::Choice, "Network", "", none,
            "recurrent: RoboGen's network with oscillators; ffn: ReCoAl's feed-forward network (5 sigmoid "
            "and 1 oscillator hidden neurons).",
            kAlways, "",
            {brain::kindName(brain::BrainKind::Recurrent), brain::kindName(brain::BrainKind::FeedForward)}),
      entry("/brain/mutation/probability", "brain", K::Real, "Mutation probability", "per parameter",
            kProbability, "Chance that each weight and neuron parameter of a child is mutated."),
      entry("/brain/mutation/sigma", "brain", K::Real, "Mutation σ", "", closed(0, 1e6),
            "Gaussian σ of a weight or bias mutation."),
      entry("/brain/mutation/bound", "brain", K::Real, "Weight and bias bound", "±", closed(1e-9, 1e6),
            "Weights and biases are kept in [−bound, bound]."),
      entry("/brain/mutation/addHidden", "brain", K::Real, "Add hidden neuron", "probability", kProbability,
            "Chance per child that a hidden neuron is added.", kRecurrent),
      entry("/brain/mutation/removeHidden", "brain", K::Real, "Remove hidden neuron", "probability",
            kProbability, "Chance per child that a hidden neuron is removed.", kRecurrent),
      entry("/brain/mutation/maxHidden", "brain", K::Integer, "Hidden neuron limit", "neurons",
            closed(0, 1000), "No hidden neuron is added beyond this many.", kRecurrent),
      entry("/brain/mutation/oscillatorProbability", "brain", K::Real, "New neuron is an oscillator",
            "probability", kProbability,
            "Chance that a new output or hidden neuron is an oscillator rather than a sigmoid.", kRecurrent),

      // Fitness.
      entry("/fitness/name", "fitness", K::Choice, "Fitness function", "", none, fitnessMeaning, kAlways, "",
            fitnesses),
      entry("/fitness/trials", "fitness", K::Integer, "Trials TR", "", fitness::ranges::kTrials,
            "Evaluations per robot with different noise seeds; the best one counts."),
      entry("/fitness/base", "fitness", K::Choice, "NSGA-II base fitness", "", none,
            "The fitness whose terms NSGA-II selects on and which the plots report.", kNsga2, "", bases),
      entry("/fitness/objectives", "fitness", K::List, "NSGA-II objectives", "", none,
            "The base fitness's terms NSGA-II maximises (astar: f_a, f_g, f_gt, f_d, f_t).", kNsga2,
            "at least one; terms of the base fitness, each once"),
      entry("/fitness/stopAtGoal", "fitness", K::Bool, "Stop on reaching the goal", "", none,
            "On: an evaluation ends with fitness 10 when the goal is reached; off: it runs its whole time "
            "and scores how much nearer the core ended.",
            kGoalFitness),
      entry("/fitness/cellSize", "fitness", K::Real, "A* cell", "m", fitness::ranges::kCellSize,
            "Cell size of the grid A* plans on, for the A* fitnesses and the goal's reachability check.",
            kWithGoal, "at most 10 million cells over the arena"),
      entry("/fitness/maxParts", "fitness", K::Integer, "A*: part limit", "parts", fitness::ranges::kMaxParts,
            "Robots with more parts score 0 without being simulated.", kAstar),
      entry("/fitness/finalDistance", "fitness", K::Choice, "A*: final distance d_f", "", none,
            "How f_d measures the distance left to the goal: straight, the straight line (the thesis's Eq. "
            "4.5); route, the length of the A* route from the core's final cell around the obstacles; "
            "closest, the shortest such route length of the evaluation (sampled every second and at the "
            "end).",
            kAstarFamily, "", currentWords(fitness::kFinalDistanceWords)),
      entry("/fitness/stationarySpeed", "fitness", K::Real, "Stationary below", "m/s",
            fitness::ranges::kStationarySpeed,
            "A control step slower than this counts as standing still (the f_t term).", kAstarFamily),
      entry("/fitness/trackingWeight", "fitness", K::Real, "Path-tracking weight", "",
            fitness::ranges::kTrackingWeight,
            "Weight of the path-tracking term f_a (astar-replan's default is 2).", kAstarFamily),
      entry("/fitness/replanInterval", "fitness", K::Real, "Replan interval", "s",
            fitness::ranges::kReplanInterval, "Time between A* replans from where the robot is.", kReplan),

      // Learning.
      entry("/learning/enabled", "learning", K::Bool, "Lifetime learning (ReCoAl)", "", none,
            "On: each robot learns its brain's weights (OLPOMDP) before its fitness is measured; off: the "
            "standard EA."),
      entry("/learning/method", "learning", K::Choice, "Learning method", "", none,
            "thesis: the thesis's Algorithm 4; stochastic: OLPOMDP with a Gaussian policy (feed-forward "
            "brains only).",
            kLearning, "stochastic needs brain kind ffn", learning::learningMethodNames()),
      entry("/learning/episodes", "learning", K::Integer, "Episodes EP", "", learning::ranges::kEpisodes,
            "Learning episodes per robot.", kLearning),
      entry("/learning/episodeSeconds", "learning", K::Real, "Episode length", "s",
            learning::ranges::kEpisodeSeconds, "Simulated time of one learning episode.", kLearning,
            "at least one control period"),
      entry("/learning/reward", "learning", K::Choice, "Reward", "", none,
            "euclid: nearing the goal (Eq. 5.23); steer: heading to it (Eq. 5.24); sensor: avoiding "
            "obstacles seen by the IR sensors (Eq. 5.25).",
            kLearning, "", learning::rewardNames()),
      entry("/learning/alpha", "learning", K::Real, "Learning rate α", "", learning::ranges::kAlpha,
            "Step size of the policy-gradient update.", kLearning),
      entry("/learning/beta", "learning", K::Real, "Trace discount β", "", learning::ranges::kBeta,
            "Discount of the eligibility trace.", kLearning),
      entry("/learning/writeBack", "learning", K::Bool, "Lamarckian write-back", "", none,
            "On: the learned brain is inherited (Lamarckian); off: the evolved one (Baldwinian).", kLearning),
      entry("/learning/recordMotorSteps", "learning", K::Integer, "Motor steps recorded", "steps",
            learning::ranges::kRecordMotorSteps,
            "Control steps of motor signals kept from the first and last episode.", kLearning),
      entry("/learning/explorationSigma", "learning", K::Real, "Exploration σ", "output range",
            learning::ranges::kExplorationSigma,
            "σ of the Gaussian action noise, in the motor output's [0, 1] range.", kStochastic),
      entry("/learning/baselineSteps", "learning", K::Integer, "Reward baseline τ", "steps",
            learning::ranges::kBaselineSteps, "Time constant of the running-mean reward baseline.",
            kStochastic),

      // Simulation.
      entry("/sim/engine", "sim", K::Choice, "Physics engine", "", none,
            "recolab: ReCoLab's own engine for one robot (about five times as fast on RoboGen's starfish; "
            "named robot before 0.9.0, still read); bullet: the same model in Bullet, the reference.",
            kAlways, "", currentWords(sim::kEngineWords)),
      entry("/sim/seconds", "sim", K::Real, "Evaluation length", "s", sim::ranges::kSeconds,
            "Simulated time of one fitness evaluation.", kAlways, "at least one control period"),
      entry("/sim/timeStep", "sim", K::Real, "Physics step", "s", sim::ranges::kTimeStep,
            "Simulated time of one physics step."),
      entry("/sim/actuationHz", "sim", K::Real, "Actuation rate", "Hz", sim::ranges::kActuationHz,
            "How often the brain reads the sensors and sets the servo targets."),
      entry("/sim/gravity", "sim", K::Real, "Gravity", "m/s²", sim::ranges::kGravity,
            "Downward acceleration."),
      entry("/sim/solverIterations", "sim", K::Integer, "Solver iterations", "",
            sim::ranges::kSolverIterations, "Most constraint-solver sweeps per physics step."),
      entry(
          "/sim/jointSolver", "sim", K::Choice, "Hinge solver", "", none,
          "articulated: the hinges exactly, as ODE's exact step (physics revision 6); direct: revision 5's; "
          "sweeps: Gauss-Seidel passes (revision 4).",
          kRecolabEngine, "", currentWords(sim::kJointSolverWords)),
      entry("/sim/jointIterations", "sim", K::Integer, "Hinge passes per iteration", "",
            sim::ranges::kJointIterations,
            "Gauss-Seidel passes over the hinge rows in each solver iteration when the hinges are swept.",
            kSwept),
      entry("/sim/contactPoints", "sim", K::Choice, "Contact points", "", none,
            "fresh: found anew every step, as ODE gives them to RoboGen; persistent: kept between steps "
            "(physics revision 4).",
            kRecolabEngineRobogen, "", currentWords(sim::kContactPointsWords)),
      entry("/sim/bulletContacts", "sim", K::Choice, "Contact model (bullet)", "", none,
            "robogen: RoboGen's soft contacts and friction; bullet: Bullet's own (physics revision 6 and "
            "earlier).",
            kBulletRobogen, "", currentWords(sim::kBulletContactsWords)),
      entry("/sim/bulletSolver", "sim", K::Choice, "Constraint solver (bullet)", "", none,
            "dantzig: every step's rows solved exactly as one LCP, as ODE solves RoboGen's steps (physics "
            "revision 10); sequential: Bullet's sequential impulses (revision 9 and earlier).",
            kBulletRobogen, "", currentWords(sim::kBulletSolverWords)),
      entry("/sim/frictionBounds", "sim", K::Choice, "Friction bounds", "", none,
            "ode: μ times the normal impulse solved without friction, as ODE bounds friction for RoboGen "
            "(physics revision 8); coupled: μ times the final normal impulse (revisions 6 and 7).",
            kArticulatedRobogen, "", currentWords(sim::kFrictionBoundsWords)),
      entry("/sim/rowCouplings", "sim", K::Choice, "Row couplings", "", none,
            "schur: the servo, contact and friction rows' couplings through the hinges from the hinge "
            "factor's forward solve, symmetric systems solved as such (physics revision 11); responses: "
            "from every row's response on every body (revisions 6 to 10). The same solution, rounded "
            "differently.",
            kArticulatedRobogen, "", currentWords(sim::kRowCouplingsWords)),
      entry("/sim/partPlacement", "sim", K::Choice, "Part placement", "", none,
            "robogen: the parts where RoboGen's single-precision build puts them, up to 3 mm off the exact "
            "layout (physics revision 10); exact: the exact layout (revision 8 and earlier); robogen-1mm: "
            "RoboGen's where every part is within 1 mm of the exact layout, else exact (revision 9).",
            kRobogenBody, "", currentWords(sim::kPartPlacementWords)),
      entry("/sim/irHits", "sim", K::Choice, "IR sensor hits", "", none,
            "nearest: an IR sensor reads the nearest thing its ray meets (every physics revision so far); "
            "robogen: what RoboGen's sensor keeps, the floor if the ray reaches it, else an arena box, else "
            "the nearest of the robot's boxes (ODE reports the ray's contacts in that order).",
            kAlways, "", currentWords(sim::kIrHitsWords)),
      entry("/sim/selfCollision", "sim", K::Bool, "Parts collide with each other", "", none,
            "On: a robot's parts collide with each other (RoboGen's rule); off: only with the floor and the "
            "arena."),
      entry("/sim/acosTurnRate", "sim", K::Bool, "Gyroscope as revision 4", "", none,
            "On: the core's turn rate from acos in single precision, as physics revision 4 and earlier read "
            "it; off: from atan2.",
            kRobogenBody),
      entry("/sim/startHeight", "sim", K::Real, "Start height", "m", sim::ranges::kStartHeight,
            "Gap between the robot's lowest point and the floor at the start (RoboGen drops robots from 2 "
            "mm)."),
      entry("/sim/holdSteps", "sim", K::Integer, "Hold steps", "steps", sim::ranges::kHoldSteps,
            "Physics steps before the brain first acts, the servos holding their zero position."),
      entry("/sim/servo/maxVelocity", "sim", K::Real, "Servo speed limit", "rad/s", sim::ranges::kServoLimit,
            "Fastest a servo turns."),
      entry("/sim/servo/maxTorque", "sim", K::Real, "Servo torque limit", "N·m", sim::ranges::kServoLimit,
            "Strongest torque a servo gives."),
      entry("/sim/servo/proportionalGain", "sim", K::Real, "Servo gain", "", sim::ranges::kServoLimit,
            "Proportional gain of the servo's velocity control."),
      entry("/sim/servo/rangeDeg", "sim", K::Real, "Servo range", "°", sim::ranges::kServoRangeDeg,
            "The network's output [0, 1] maps to [−range, +range]."),
      entry("/sim/noise/sensorSigma", "sim", K::Real, "Sensor noise σ", "sensor units",
            sim::ranges::kSensorSigma, "Gaussian noise added to every sensor reading."),
      entry("/sim/noise/motorFraction", "sim", K::Real, "Motor noise", "fraction of signal",
            sim::ranges::kMotorFraction, "Uniform noise on every motor signal, proportional to it."),
      entry("/sim/maxLinearVelocity", "sim", K::Real, "Divergence: speed limit", "m/s",
            sim::ranges::kDivergenceLimit, "A body faster than this ends the evaluation as invalid."),
      entry("/sim/maxAngularVelocity", "sim", K::Real, "Divergence: turn rate limit", "rad/s",
            sim::ranges::kDivergenceLimit, "A body turning faster than this ends the evaluation as invalid."),
      entry("/sim/maxSeparation", "sim", K::Real, "Divergence: joint separation limit", "m",
            sim::ranges::kDivergenceLimit,
            "A part further than this from its joint partner ends the evaluation as invalid."),
  };
}

const Json& defaultExperimentJson() {
  static const Json j = toJson(Experiment{});
  return j;
}

}  // namespace

const std::vector<ParameterGroup>& parameterGroups() {
  static const std::vector<ParameterGroup> groups = {
      {"general", "Experiment"}, {"ea", "Evolution"},      {"body", "Body"},      {"brain", "Brain"},
      {"fitness", "Fitness"},    {"learning", "Learning"}, {"sim", "Simulation"},
  };
  return groups;
}

const std::vector<Parameter>& experimentParameters() {
  static const std::vector<Parameter> table = buildTable();
  return table;
}

const Parameter* findParameter(std::string_view pointer) {
  for (const Parameter& p : experimentParameters())
    if (p.pointer == pointer) return &p;
  return nullptr;
}

Json Parameter::defaultValue() const {
  const auto ptr = Json::json_pointer(pointer);
  const Json& d = defaultExperimentJson();
  return d.contains(ptr) ? d.at(ptr) : Json();
}

std::string Parameter::rangeText() const {
  return range ? range->text(kind == ParameterKind::Integer) : std::string();
}

RunCost runCost(const Experiment& e) {
  RunCost c;
  c.robots = static_cast<long long>(e.ea.mu) + static_cast<long long>(e.ea.lambda) * e.ea.generations;
  c.evaluations = c.robots * e.fitness.trials;
  // With learning, the trials run before it (the fitness before learning) and after it.
  const double trialSeconds = e.fitness.trials * e.sim.seconds * (e.learning.enabled ? 2.0 : 1.0);
  const double learningSeconds = e.learning.enabled ? e.learning.episodes * e.learning.episodeSeconds : 0.0;
  c.simulatedSeconds = static_cast<double>(c.robots) * (trialSeconds + learningSeconds);
  return c;
}

double RunCost::wallSeconds(double speed, int threads) const {
  if (!(speed > 0.0) || threads < 1) return -1.0;
  return simulatedSeconds / (speed * threads);
}

double measureSimulationSpeed(const Experiment& experiment, double budgetSeconds) {
  Experiment e = experiment;
  e.learning.enabled = false;
  e.fitness = fitness::defaultFitnessConfig("distance");
  e.goal.clear();
  e.sim.seconds = std::min(e.sim.seconds, 2.0);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  double simulated = 0.0;
  Rng rng(e.seed);
  const robot::RandomRobotConfig rc = randomRobotConfig(e);
  for (std::uint64_t id = 1;; ++id) {
    robot::Robot r = robot::randomRobot(rng, rc);
    r.provenance.id = id;
    const EvaluationResult result = evaluateRobot(e, r, e.seed);
    if (result.valid) simulated += e.sim.seconds;
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (wall >= budgetSeconds || id >= 1000) return simulated > 0.0 ? simulated / wall : 0.0;
  }
}

std::string parametersReference() {
  std::ostringstream md;
  md << "# Experiment parameters\n\n"
        "Every field of an experiment file ([formats.md](formats.md#experiment)), group by group as the "
        "workbench's Parameters view shows them. Every field is optional: an absent field takes the default "
        "shown. A value outside its range is refused with the field's JSON pointer and the reason; the "
        "workbench lists every such problem at once. \"Applies\" says when a field has an effect.\n\n"
        "This page is generated from the parameter table in the core "
        "(`core/src/evolution/parameters.cpp`); a test checks that it matches.\n";
  for (const ParameterGroup& g : parameterGroups()) {
    md << "\n## " << g.title << "\n\n";
    md << "| Field | Meaning | Unit | Range | Default | Applies |\n|---|---|---|---|---|---|\n";
    for (const Parameter& p : experimentParameters()) {
      if (p.group != g.key) continue;
      std::string range = p.rangeText();
      if (!p.choices.empty()) {
        for (const auto& c : p.choices) range += (range.empty() ? "" : ", ") + ("`" + c + "`");
      }
      if (!p.rule.empty()) range += (range.empty() ? "" : "; ") + p.rule;
      std::string def;
      if (p.kind == ParameterKind::Object)
        def = "the arena named by arenaFile";
      else
        def = "`" + p.defaultValue().dump() + "`";
      const std::string applies = p.applies.empty() ? "always" : p.applies;
      std::string meaning = p.meaning;
      md << "| `" << p.pointer << "` | **" << p.label << ".** " << meaning << " | " << p.unit << " | "
         << range << " | " << def << " | " << applies << " |\n";
    }
  }
  return md.str();
}

}  // namespace recolab::evolution
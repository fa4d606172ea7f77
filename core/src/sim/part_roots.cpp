// SPDX-License-Identifier: GPL-3.0-or-later
// Part roots and RoboGen's racing fitness, from a simulation's link poses (sim/simulation.hpp).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "recolab/sim/simulation.hpp"

namespace recolab::sim {

std::vector<Eigen::Vector3d> partRoots(const body::Assembly& assembly, const std::vector<LinkPose>& links) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(assembly.parts.size());
  std::size_t link = 0;
  for (const auto& p : assembly.parts) {
    const LinkPose& l = links.at(link);
    const Eigen::Quaterniond q(l.qw, l.qx, l.qy, l.qz);
    out.push_back(Eigen::Vector3d(l.px, l.py, l.pz) + q * p.geometry.links.at(0).boxes.at(0).center);
    link += p.geometry.links.size();
  }
  return out;
}

double racingDistance(const std::vector<Eigen::Vector3d>& roots, const CorePose& start) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& r : roots) best = std::min(best, std::hypot(r.x() - start.x, r.y() - start.y));
  return best;
}

}  // namespace recolab::sim

// SPDX-License-Identifier: GPL-3.0-or-later
#include <Eigen/Geometry>
#include <algorithm>

#include "recolab/sim/simulation.hpp"

namespace recolab::sim {

LinkPose interpolate(const LinkPose& a, const LinkPose& b, double alpha) {
  const float t = static_cast<float>(std::clamp(alpha, 0.0, 1.0));
  const Eigen::Quaternionf qa(a.qw, a.qx, a.qy, a.qz), qb(b.qw, b.qx, b.qy, b.qz);
  const Eigen::Quaternionf q = qa.slerp(t, qb).normalized();  // Eigen's slerp takes the shorter arc
  return {a.px + t * (b.px - a.px),
          a.py + t * (b.py - a.py),
          a.pz + t * (b.pz - a.pz),
          q.w(),
          q.x(),
          q.y(),
          q.z()};
}

}  // namespace recolab::sim

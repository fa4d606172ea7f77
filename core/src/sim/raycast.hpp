// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Exact ray casts against boxes and the floor plane, for the IR and light sensors. The arena is a plane
// plus boxes, and so is the robot, so a slab test is all a sensor needs: no allocation, no broadphase
// query, and several times cheaper than going through Bullet's generic convex-cast ray test.

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace recolab::sim::detail {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

/// An oriented box in the world frame.
struct RayBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns are the box axes
  Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();
};

/// Where the line `origin` + t `dir` is inside `box`: t in [enter, leave], or false if it misses it. An axis
/// along which `dir` is 0, or shorter than `parallel`, counts as parallel to the box's faces there.
inline bool rayBoxSpan(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const RayBox& box,
                       double parallel, double& enter, double& leave) {
  const Eigen::Vector3d o = box.axes.transpose() * (origin - box.center);
  const Eigen::Vector3d d = box.axes.transpose() * dir;
  enter = -std::numeric_limits<double>::infinity();
  leave = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double h = box.halfExtents[i];
    if (d[i] == 0.0 || std::abs(d[i]) < parallel) {
      if (std::abs(o[i]) > h) return false;  // parallel to this slab and outside it
      continue;
    }
    double t1 = (-h - o[i]) / d[i], t2 = (h - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    enter = std::max(enter, t1);
    leave = std::min(leave, t2);
  }
  return enter <= leave;
}

/// Distance from `origin` along the unit direction `dir` to the first point of `box` within `maxDist`
/// (0 if the origin is inside), or kNoHit.
inline double rayBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double maxDist,
                     const RayBox& box) {
  double enter, leave;
  if (!rayBoxSpan(origin, dir, box, 1e-12, enter, leave)) return kNoHit;
  const double from = std::max(0.0, enter), to = std::min(maxDist, leave);
  return from <= to ? from : kNoHit;
}

/// ODE's ray-box test (dCollideRayBox), as RoboGen's IR sensor sees a box: the distance to where the ray
/// enters `box` within `maxDist`, or where it leaves it if it starts inside, else kNoHit.
inline double rayBoxOde(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double maxDist,
                        const RayBox& box) {
  double enter, leave;
  if (!rayBoxSpan(origin, dir, box, 0.0, enter, leave)) return kNoHit;
  const double t = enter >= 0.0 ? enter : leave;
  return t < 0.0 || t > maxDist ? kNoHit : t;
}

/// Distance to the floor plane z = 0 (seen from above) within `maxDist`, or kNoHit.
inline double rayFloor(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double maxDist) {
  if (!(dir.z() < 0.0)) return kNoHit;
  const double t = std::max(0.0, -origin.z() / dir.z());
  return t <= maxDist ? t : kNoHit;
}

}  // namespace recolab::sim::detail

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

/// Distance from `origin` along the unit direction `dir` to the first point of `box` within `maxDist`
/// (0 if the origin is inside), or kNoHit.
inline double rayBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double maxDist,
                     const RayBox& box) {
  const Eigen::Vector3d o = box.axes.transpose() * (origin - box.center);
  const Eigen::Vector3d d = box.axes.transpose() * dir;
  double tmin = 0.0, tmax = maxDist;
  for (int i = 0; i < 3; ++i) {
    const double h = box.halfExtents[i];
    if (std::abs(d[i]) < 1e-12) {
      if (std::abs(o[i]) > h) return kNoHit;  // parallel to this slab and outside it
      continue;
    }
    double t1 = (-h - o[i]) / d[i], t2 = (h - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    tmin = std::max(tmin, t1);
    tmax = std::min(tmax, t2);
    if (tmin > tmax) return kNoHit;
  }
  return tmin;
}

/// ODE's ray-box test (dCollideRayBox), as RoboGen's IR sensor sees a box: the distance to where the ray
/// enters `box` within `maxDist`, or where it leaves it if it starts inside, else kNoHit.
inline double rayBoxOde(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double maxDist,
                        const RayBox& box) {
  const Eigen::Vector3d o = box.axes.transpose() * (origin - box.center);
  const Eigen::Vector3d d = box.axes.transpose() * dir;
  double enter = -std::numeric_limits<double>::infinity(), leave = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double h = box.halfExtents[i];
    if (d[i] == 0.0) {
      if (std::abs(o[i]) > h) return kNoHit;  // parallel to this slab and outside it
      continue;
    }
    double t1 = (-h - o[i]) / d[i], t2 = (h - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    enter = std::max(enter, t1);
    leave = std::min(leave, t2);
  }
  if (enter > leave) return kNoHit;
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

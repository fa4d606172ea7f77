// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Conversions from the robot model's Eigen (double) geometry to Bullet's LinearMath (single precision),
// shared by the Bullet world (bullet_engine.cpp) and ReCoLab's engine (robot_engine.cpp). Internal to the
// simulator.

#include <LinearMath/btTransform.h>

#include <Eigen/Geometry>

#include "raycast.hpp"

namespace recolab::sim::detail {

inline btVector3 bt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}

inline btTransform bt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  const btMatrix3x3 m(
      static_cast<btScalar>(r(0, 0)), static_cast<btScalar>(r(0, 1)), static_cast<btScalar>(r(0, 2)),
      static_cast<btScalar>(r(1, 0)), static_cast<btScalar>(r(1, 1)), static_cast<btScalar>(r(1, 2)),
      static_cast<btScalar>(r(2, 0)), static_cast<btScalar>(r(2, 1)), static_cast<btScalar>(r(2, 2)));
  return btTransform(m, bt(Eigen::Vector3d(t.translation())));
}

/// An arena box's pose (its centre and axes) as a Bullet transform.
inline btTransform bt(const RayBox& box) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = box.axes;
  pose.translation() = box.center;
  return bt(pose);
}

}  // namespace recolab::sim::detail

// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to the body library: the part geometry of the Recolab3 body model (physics revisions 1-3),
// which geometry.cpp dispatches to for bodies stored with those revisions.

#include "recolab/body/geometry.hpp"

namespace recolab::body::detail {

/// A box of `size` (full lengths) centred at `center` of a part frame, with its axes as columns of `axes`.
inline Box makeBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double mass,
                   const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity()) {
  Box b;
  b.center = center;
  b.halfExtents = 0.5 * size;
  b.mass = mass;
  b.axes = axes;
  return b;
}

/// A cylinder of `radius` and `length` along the part frame's +x, centred at `center`.
inline Box makeCylinder(const Eigen::Vector3d& center, double radius, double length, double mass) {
  Box b = makeBox(center, {length, 2 * radius, 2 * radius}, mass);
  b.cylinder = true;
  return b;
}

/// Part geometry of the Recolab3 model (geometry_recolab3.cpp).
PartGeometry recolab3PartGeometry(PartType type, std::span<const double> params);
/// Recolab3's child frame: the slot frame turned by `orientation` quarter turns about the slot's outward +x.
Eigen::Isometry3d recolab3ChildFrame(const PartGeometry& g, int slot, int orientation);

}  // namespace recolab::body::detail

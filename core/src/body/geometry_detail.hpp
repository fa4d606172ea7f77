#pragma once
// Internal to the body library: the part geometry of the Recolab3 body model (physics revisions 1-3),
// which geometry.cpp dispatches to for bodies stored with those revisions.

#include "recolab/body/geometry.hpp"

namespace recolab::body::detail {

/// Part geometry of the Recolab3 model (geometry_recolab3.cpp).
PartGeometry recolab3PartGeometry(PartType type, std::span<const double> params);
/// Recolab3's child frame: the slot frame turned by `orientation` quarter turns about the slot's outward +x.
Eigen::Isometry3d recolab3ChildFrame(const PartGeometry& g, int slot, int orientation);

}  // namespace recolab::body::detail

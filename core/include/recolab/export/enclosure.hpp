// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Whether the core holds the electronics: the free space inside RoboGen's printed core
/// (Core_FDM.stl), measured from its mesh, against the boards and battery of the bill of materials.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "recolab/export/mesh.hpp"

namespace recolab::exporter {

/// The largest axis-aligned box of empty space grown from the centre of `mesh`'s bounds, in the mesh's
/// frame (mm). The mesh is classified on a voxel grid of `voxelMm` (a voxel is solid when its centre is
/// inside, by the parity of crossings along z); the box starts at the centre voxel, which must be empty, and
/// grows one layer at a time on each of its six sides, round robin, while the new layer is empty. Throws
/// Error if the centre is solid.
Bounds freeBoxAtCentre(const Mesh& mesh, double voxelMm = 0.25);

/// A bought component that would go in the core, with its outline (mm) and where the numbers come from.
struct Component {
  std::string name;
  Eigen::Vector3d sizeMm;  ///< length, width, height
  std::string source;
};
/// The electronics of the bill of materials: the Arduino Leonardo, the MPU-6050 breakout, the battery.
std::vector<Component> coreElectronics();

/// Whether a box of `size` fits in a box of `space` in some axis-aligned orientation.
bool fitsIn(const Eigen::Vector3d& size, const Eigen::Vector3d& space);

/// The core's free space (RoboGen's Core_FDM.stl, measured) and each component's fit.
struct ElectronicsFit {
  Eigen::Vector3d cavityMm = Eigen::Vector3d::Zero();   ///< sorted: largest first
  Eigen::Vector3d outsideMm = Eigen::Vector3d::Zero();  ///< the core's outer bounds, sorted
  std::vector<std::pair<Component, bool>> components;
  bool allFit = false;
  std::string statement;  ///< one paragraph for the sheet: the numbers, and the enclosure used instead
};
ElectronicsFit coreElectronicsFit();

}  // namespace recolab::exporter

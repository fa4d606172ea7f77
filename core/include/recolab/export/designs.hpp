// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file RoboGen's printable part designs (resources/robogen-parts/, lis-epfl/robogen 8b710b9,
/// printing-3D/) and where each sits on ReCoLab's part frames; OpenSCAD for the parametric bar's halves.
///
/// Placement: RoboGen's visualiser (src/utils/RobogenUtils.cpp, src/render/Mesh.cpp) centres a model on its
/// bounding box, turns it by a fixed attitude and shifts it by a fixed offset from the centre of the box it
/// belongs to (the slot plate of a hinge side, the core's box). The FDM print files share the visualiser
/// models' frames (same bounds), except the active hinge's servo holder, matched to the visualiser's holder
/// by its faces. Each design is then moved along the part's x axis (at most 0.375 mm) so that its connection
/// plate's outer face lies on the simulated slot face, where the mating part's plate is screwed on.

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/export/mesh.hpp"
#include "recolab/export/process.hpp"

namespace recolab::exporter {

/// Where RoboGen's designs are shipped, relative to the data directories (recolab::dataFile).
inline constexpr const char* kRobogenPartsDir = "resources/robogen-parts";

/// One printed piece of a RoboGen design.
struct DesignPiece {
  std::string file;   ///< file name under kRobogenPartsDir
  std::string piece;  ///< "" (one-piece part), "parent"/"child" (hinges, rotational parts), "partA"/"partB"
  int link = 0;       ///< the part's link it belongs to (0: parent side)
  /// Scale of the file's mesh (its own axes, about its origin), applied before partFromFile: RoboGen's wheels
  /// and wheg are drawn at the evolved radius; (1, 1, 1) for every other design.
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d partFromFile = Eigen::Isometry3d::Identity();  ///< scaled file (mm) to part frame (mm)
  Eigen::Matrix3d printFromFile = Eigen::Matrix3d::Identity();     ///< print orientation (rotation only)
};

/// RoboGen's print designs for a part type (empty: RoboGen has no print file for it; the parametric joint's
/// halves come from OpenSCAD templates, see scadBarPieces). `params` are the part's evolvable parameters: the
/// wheels' and the wheg's radius scales their design (body::wheelRadius; empty: its default). A wheel's or
/// the wheg's design covers its turning link (1) only; its parent-side slot plate (link 0) has no
/// admesh-clean RoboGen file (ActiveRotation_Motor_Holder.stl and PassiveRotation_Frame.stl are two shells
/// each), so the CAD export makes that piece itself (cad.cpp). The rotator has none (its
/// ActiveRotation_Connection.stl has a zero-area triangle, so it is not a closed manifold): the CAD export
/// makes both its pieces.
std::vector<DesignPiece> robogenDesigns(body::PartType type, std::span<const double> params = {});

/// A parametric bar's two halves made by OpenSCAD from RoboGen's templates with the evolved length (m) and
/// tilt (deg): "parent" (ParametricPartBTemplate, partB(alpha = tilt)), "child" (ParametricPartATemplate,
/// partA(length, beta = 0)). `partFromFile` places them on the part frame with the bar at `tiltRad`.
/// Throws Error (with OpenSCAD's messages) if OpenSCAD fails.
struct ScadPiece {
  DesignPiece design;
  Mesh mesh;  ///< in the file frame (mm)
};
std::vector<ScadPiece> scadBarPieces(const std::filesystem::path& openscad, double lengthMetres,
                                     double tiltRad);

/// The union of closed meshes by OpenSCAD (CGAL): one closed solid. Throws Error if OpenSCAD fails.
Mesh scadUnion(const std::filesystem::path& openscad, const std::vector<Mesh>& meshes);

}  // namespace recolab::exporter

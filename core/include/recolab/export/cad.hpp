// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file CAD export of a body (SPEC §8): printed pieces with their evolved parameters applied, and the
/// assembled robot, as closed manifold meshes in millimetres (see mesh.hpp for the meshing method).
///
/// Pieces follow the simulated geometry (body::partGeometry) so the printed robot is the simulated one:
/// - fixed brick: one piece, `<robot>-<id>-fixed_brick.stl`;
/// - parametric joint: one piece (slot plate, knuckle, bar of the evolved length, slot plate turned by
///   the evolved tilt), `<robot>-<id>-parametric_joint.stl`; a knuckle tilted so far that it would reach
///   behind the connection face (into the parent) is cut at that face within the slot footprint;
/// - active hinge: two pieces, `-parent` (slot plate + servo frame) and `-child` (the slot plate screwed to
///   the servo horn); the servo itself is bought, not printed;
/// - passive hinge: two pieces, `-parent` and `-child` (slot plate + leaf each).
/// Parts the catalogue marks as not printable (core, sensors) get no STL but are in the assembly.
/// Every connection face carries a shallow square key recess (kRecessEdge × kRecessEdge × kRecessDepth) to
/// locate the mating part; recesses are blind, so each piece stays one genus-0 shell.

#include <filesystem>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/export/mesh.hpp"

namespace recolab::exporter {

inline constexpr double kMillimetresPerMetre = 1000.0;
inline constexpr double kRecessEdge = 10.0;  ///< key recess edge on connection faces, mm
inline constexpr double kRecessDepth = 0.5;  ///< key recess depth, mm

struct CadOptions {
  MeshingOptions meshing;                    ///< pieces and per-part meshes
  MeshingOptions assembly{1.0, 30'000'000};  ///< the fused assembly (coarser lattice: it is for viewing)
  bool recesses = true;                      ///< key recesses on connection faces of printed pieces
};

/// One printed piece of a part, meshed in the part frame (mm).
struct PrintedPiece {
  std::string partId;
  body::PartType type = body::PartType::FixedBrick;
  std::string piece;  ///< "" for one-piece parts; "parent" / "child" for the two pieces of a hinge
  Mesh mesh;
  double volume = 0.0;  ///< mm³

  /// `<robot>-<part id>-<type>.stl`, or `<robot>-<part id>-<type>-<piece>.stl` for hinge pieces.
  std::string fileName(const std::string& robotName) const;
};

/// The printed pieces of one part (none for parts that are not printable).
std::vector<PrintedPiece> printedPieces(const body::BodyNode& node, const CadOptions& options = {});
/// The printed pieces of every part, in pre-order.
std::vector<PrintedPiece> printedPieces(const body::Body& body, const CadOptions& options = {});

/// The solid of a part as simulated (every box of every link, servo included), in its part frame, mm.
Solid simulatedSolid(const body::PartGeometry& geometry);

/// The whole robot as one fused closed mesh, parts placed as in simulation (assemble(), joints at zero),
/// in the robot frame, mm.
Mesh assembledMesh(const body::Body& body, const CadOptions& options = {});

/// Each part's simulated solid placed in the robot frame (one object per part, named by its id), mm.
std::vector<NamedMesh> placedPartMeshes(const body::Body& body, const CadOptions& options = {});

/// Files written by writeCad.
struct CadFiles {
  std::vector<std::filesystem::path> pieces;  ///< one STL per printed piece
  std::filesystem::path assemblyStl;          ///< `<robot>-assembly.stl`: the fused robot
  std::filesystem::path assemblyObj;          ///< `<robot>-assembly.obj`: one object per part
};

/// Writes every printed piece, the fused assembly (STL) and the per-part assembly (OBJ) into `dir`.
/// Throws Error if a mesh fails its closed-manifold check (a bug, never expected) or a file cannot be
/// written.
CadFiles writeCad(const std::filesystem::path& dir, const body::Body& body, const std::string& robotName,
                  const std::vector<PrintedPiece>& pieces, const CadOptions& options = {});

}  // namespace recolab::exporter

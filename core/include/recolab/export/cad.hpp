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
/// - passive hinge: two pieces, `-parent` and `-child` (slot plate + leaf each);
/// - rotator (with robogenDesigns; RoboGen has no printable file for it): `-parent` (slot plate + a sleeve
///   holding a continuous-rotation servo of the active hinge's size, shaft along +x) and `-child` (the
///   turning plate, with a pocket for the servo horn, screwed onto it; the child's slot on its face).
/// Parts the catalogue marks as not printable (core, sensors) get no STL but are in the assembly.
/// Every connection face carries a shallow square key recess (kRecessEdge × kRecessEdge × kRecessDepth) to
/// locate the mating part; recesses are blind, so each piece stays one genus-0 shell.

#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/export/mesh.hpp"

namespace recolab::exporter {

inline constexpr double kMillimetresPerMetre = 1000.0;
inline constexpr double kRecessEdge = 10.0;  ///< key recess edge on connection faces, mm
inline constexpr double kRecessDepth = 0.5;  ///< key recess depth, mm

/// Meshes of design files (RoboGen's STLs), each read once (readMesh) and shared by every part and every
/// call that reads through the cache. Thread-safe: a thread asking for a file another thread is reading
/// waits for that read. A file that cannot be read is not kept: the next call reads it again.
class DesignMeshCache {
 public:
  /// The mesh in `file`; throws Error as readMesh does.
  std::shared_ptr<const Mesh> mesh(const std::filesystem::path& file);
  /// Files read so far (successful or not).
  int reads() const;
  /// Files held.
  int size() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::filesystem::path, std::shared_future<std::shared_ptr<const Mesh>>> meshes_;
  int reads_ = 0;
};

struct CadOptions {
  MeshingOptions meshing;                    ///< pieces and per-part meshes
  MeshingOptions assembly{1.0, 30'000'000};  ///< the fused assembly (coarser lattice: it is for viewing)
  bool recesses = true;                      ///< key recesses on connection faces of printed pieces
  /// Print RoboGen's designs (designs.hpp) where RoboGen has one, and make parametric bars with OpenSCAD
  /// from RoboGen's templates; false: every piece is ReCoLab's generated box piece (the fallback).
  bool robogenDesigns = true;
  /// OpenSCAD's executable (a name looked up in $PATH, or a path); if not found, parametric bars fall back
  /// to the generated piece and the fused assembly to the simulated boxes, with a warning.
  std::string openscad = "openscad";
  /// With robogenDesigns, parametric bars are made by OpenSCAD from RoboGen's templates; false: they are
  /// ReCoLab's generated bar, OpenSCAD is not looked for and no warning is given (the 3D view, which runs
  /// no program). Other parts are RoboGen's designs either way.
  bool openScadBars = true;
  /// RoboGen's design files are read through this cache (each file once, shared by every call using it);
  /// nullptr: each call reads them.
  DesignMeshCache* designCache = nullptr;
};

/// Reads every RoboGen design file printedPieces can use into `cache`. A file that cannot be read is
/// skipped (printedPieces reports it when a part needs it).
void preloadDesigns(DesignMeshCache& cache);

/// True for a simulated box that is a servo (bought, not printed): a box of the servo's size.
bool isServo(const body::Box& box);

/// Where a printed piece's mesh comes from.
enum class PieceSource {
  Generated,      ///< ReCoLab's box piece, from the simulated geometry
  RobogenDesign,  ///< RoboGen's FDM print file (resources/robogen-parts/)
  OpenScad,       ///< OpenSCAD run on RoboGen's parametric template with the evolved values
};
const char* pieceSourceName(PieceSource source);

/// One printed piece of a part, in its print orientation (mm): the face that goes on the printer's bed at
/// z = 0, centred on the z axis. `partFromPrint` places it on its part frame (joints at zero).
struct PrintedPiece {
  std::string partId;
  body::PartType type = body::PartType::FixedBrick;
  /// "" for one-piece parts; "parent" / "child" for the two pieces of a hinge, of RoboGen's parametric
  /// bar or of a wheel or wheg (its plate, its turning piece); "partA" / "partB" for RoboGen's IR sensor
  std::string piece;
  Mesh mesh;
  double volume = 0.0;  ///< mm³
  PieceSource source = PieceSource::Generated;
  std::string design;  ///< RoboGen's file (e.g. "Core_FDM.stl") or template; empty for generated pieces
  int link = 0;        ///< the part's link the piece belongs to
  Eigen::Isometry3d partFromPrint = Eigen::Isometry3d::Identity();  ///< print frame to part frame, mm
  std::string warning;  ///< why a generated piece stands in for RoboGen's design (e.g. no OpenSCAD)

  /// `<robot>-<part id>-<type>.stl`, or `<robot>-<part id>-<type>-<piece>.stl` for hinge pieces.
  std::string fileName(const std::string& robotName) const;
};

/// The printed pieces of one part: RoboGen's designs where it has one (options.robogenDesigns), else the
/// generated pieces (none for parts the catalogue marks as not printable). A wheel or wheg has RoboGen's
/// design for its turning piece (`-child`) and a generated `-parent` piece (its slot plate, with the
/// passive wheel's axle; the servo is bought); a rotator two generated pieces (with robogenDesigns only).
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

/// The robot as printed and bought: each part's printed pieces placed on its part frame as assemble() (and
/// the simulator at t = 0) has it, one object per part named by its id; a part without printed pieces is
/// its simulated solid (servo included); each printed motor's servo (bought: active hinges, rotators, active
/// wheels and whegs) is an object of its own, `<id>-servo`, the simulated servo box. Robot frame, mm.
std::vector<NamedMesh> placedPieceMeshes(const body::Body& body, const std::vector<PrintedPiece>& pieces,
                                         const CadOptions& options = {});

/// Files written by writeCad.
struct CadFiles {
  std::vector<std::filesystem::path> pieces;  ///< one STL per printed piece
  std::filesystem::path assemblyStl;          ///< `<robot>-assembly.stl`: the fused robot
  std::filesystem::path assemblyObj;          ///< `<robot>-assembly.obj`: one object per part
  bool assemblyFromPieces = false;    ///< the fused STL is the union of the placed pieces (else the boxes)
  std::vector<std::string> warnings;  ///< fallbacks taken (no OpenSCAD, ...), one line each
};

/// Writes every printed piece, the fused assembly (STL) and the per-part assembly (OBJ) into `dir`. With
/// RoboGen's designs, the OBJ holds placedPieceMeshes and the STL their union by OpenSCAD (without
/// OpenSCAD, or if the union is not a closed manifold: the simulated boxes, assembledMesh, with a warning);
/// without, both are the simulated boxes.
/// Throws Error if a mesh fails its closed-manifold check (a bug, never expected) or a file cannot be
/// written.
CadFiles writeCad(const std::filesystem::path& dir, const body::Body& body, const std::string& robotName,
                  const std::vector<PrintedPiece>& pieces, const CadOptions& options = {});

}  // namespace recolab::exporter

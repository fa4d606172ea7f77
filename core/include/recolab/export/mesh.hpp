// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Triangle meshes for CAD export: closed solids built from unions of boxes, their checks, and
/// binary STL / OBJ writers (through Assimp, which stays a private dependency).
///
/// The namespace is `recolab::exporter` because `export` is a C++ keyword.
///
/// Meshing method: a solid is a union of boxes minus a set of "cut" boxes. It is classified on a
/// rectilinear grid whose planes are the faces of every box that is axis-aligned in the meshing frame
/// (exact), plus a uniform lattice of pitch `MeshingOptions::pitch` over boxes that are not (sampled at
/// cell centres, i.e. a staircase of that pitch). Diagonal-only (edge or vertex) contacts between filled
/// cells are removed by filling cells until the cell set is well-composed, and the boundary faces of the
/// filled cells are emitted with shared vertices. The result is always closed, 2-manifold and outward
/// oriented; the meshing frame is chosen among the boxes' own frames to make as much volume exact as
/// possible.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace recolab::exporter {

/// An indexed triangle mesh. Units are millimetres; triangles are counter-clockwise seen from outside.
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;      ///< mm
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices
  bool operator==(const Mesh&) const = default;

  /// Appends `other` (its vertices are not merged with this mesh's).
  void append(const Mesh& other);
  /// Applies a rigid transform (translation in mm) to every vertex.
  void transform(const Eigen::Isometry3d& pose);
};

/// Axis-aligned bounds of a mesh, mm.
struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};
Bounds bounds(const Mesh& mesh);

/// Signed volume (divergence theorem), mm³; positive for a closed, outward-oriented mesh.
double signedVolume(const Mesh& mesh);

/// Total area of the triangles, mm².
double surfaceArea(const Mesh& mesh);

/// Topology of a mesh, computed on its vertex indices.
struct MeshCheck {
  int vertices = 0;  ///< vertices referenced by a triangle
  int edges = 0;     ///< distinct undirected edges
  int triangles = 0;
  int degenerateTriangles = 0;  ///< repeated vertex index or zero area
  int boundaryEdges = 0;        ///< used by one triangle only
  int nonManifoldEdges = 0;     ///< used by three or more triangles
  int misorientedEdges = 0;     ///< used twice in the same direction (inconsistent winding)
  int shells = 0;               ///< edge-connected components
  int euler = 0;                ///< V − E + F over the whole mesh (2 per genus-0 shell)
  double volume = 0.0;          ///< signed, mm³

  /// Every edge shared by exactly two oppositely oriented triangles, no degenerate triangle, volume > 0.
  bool closedManifold() const;
  /// One line for error messages and logs.
  std::string describe() const;
};
MeshCheck checkMesh(const Mesh& mesh);

/// A box of a solid: centre (mm), axes (columns, unit, orthonormal) and half extents (mm).
struct SolidBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();
};

/// A solid: the union of `add` minus the union of `cut`, in one frame (mm).
struct Solid {
  std::vector<SolidBox> add;
  std::vector<SolidBox> cut;
};

struct MeshingOptions {
  double pitch = 0.5;                 ///< lattice pitch for boxes not aligned with the meshing frame, mm
  std::size_t maxCells = 30'000'000;  ///< grid size limit; the pitch is doubled until the grid fits
};

/// Closed manifold mesh of `solid` (see the file comment). Throws Error if the solid is empty or cannot be
/// meshed within `maxCells` even at a coarse pitch.
Mesh meshSolid(const Solid& solid, const MeshingOptions& options = {});

/// Writes a binary STL (through Assimp's "stlb" exporter) with per-facet normals. Throws Error naming the
/// file on failure.
void writeStl(const std::filesystem::path& file, const Mesh& mesh, const std::string& name);

/// Reads a triangle mesh file (STL, ASCII or binary, or anything else Assimp reads), in the file's units,
/// with vertices welded on exact coordinates (an STL stores every facet's corners separately) and facets
/// whose corners weld together dropped. Throws Error naming the file if it cannot be read or is empty.
Mesh readMesh(const std::filesystem::path& file);

/// A named object of an OBJ file.
struct NamedMesh {
  std::string name;
  Mesh mesh;
};
/// Writes a Wavefront OBJ (no material file) with one object per entry. Throws Error naming the file.
void writeObj(const std::filesystem::path& file, const std::vector<NamedMesh>& objects);

}  // namespace recolab::exporter

// SPDX-License-Identifier: GPL-3.0-or-later
// The box-union mesher: exact volumes and areas of aligned solids, closedness after edge/vertex-only
// contacts, staircase error bounds for tilted boxes, and the STL writer's file layout.

#include "recolab/export/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/export/stl_check.hpp"
#include "support/fixtures.hpp"

namespace recolab::exporter {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

SolidBox box(Vector3d center, Vector3d size, Matrix3d axes = Matrix3d::Identity()) {
  SolidBox b;
  b.center = center;
  b.halfExtents = 0.5 * size;
  b.axes = axes;
  return b;
}

double area(const Mesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles) {
    const auto& p = m.vertices[static_cast<std::size_t>(t[0])];
    a += 0.5 * (m.vertices[static_cast<std::size_t>(t[1])] - p)
                   .cross(m.vertices[static_cast<std::size_t>(t[2])] - p)
                   .norm();
  }
  return a;
}

TEST(MeshSolid, SingleBoxIsTwelveTrianglesWithExactVolumeAndArea) {
  Solid s;
  s.add.push_back(box({1, 2, 3}, {10, 20, 30}));
  const Mesh m = meshSolid(s);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_NEAR(signedVolume(m), 6000.0, test::kTight);
  EXPECT_NEAR(area(m), 2 * (200 + 600 + 300), test::kTight);
  const MeshCheck c = checkMesh(m);
  EXPECT_TRUE(c.closedManifold()) << c.describe();
  EXPECT_EQ(c.shells, 1);
  EXPECT_EQ(c.euler, 2);
  const Bounds b = bounds(m);
  EXPECT_NEAR(b.min.x(), -4, test::kExact);
  EXPECT_NEAR(b.max.z(), 18, test::kExact);
}

TEST(MeshSolid, OverlappingUnionCountsSharedVolumeOnce) {
  Solid s;
  s.add.push_back(box({0, 0, 0}, {10, 10, 10}));
  s.add.push_back(box({5, 0, 0}, {10, 10, 10}));  // overlaps by half
  const Mesh m = meshSolid(s);
  EXPECT_NEAR(signedVolume(m), 1500.0, test::kTight);
  const MeshCheck c = checkMesh(m);
  EXPECT_TRUE(c.closedManifold()) << c.describe();
  EXPECT_EQ(c.euler, 2);
}

TEST(MeshSolid, BlindCutRemovesItsVolumeAndKeepsGenusZero) {
  Solid s;
  s.add.push_back(box({0, 0, 0}, {20, 20, 20}));
  s.cut.push_back(box({0, 0, 9.75}, {10, 10, 0.5}));  // 0.5 mm deep recess in the top face
  const Mesh m = meshSolid(s);
  EXPECT_NEAR(signedVolume(m), 8000.0 - 50.0, test::kTight);
  const MeshCheck c = checkMesh(m);
  EXPECT_TRUE(c.closedManifold()) << c.describe();
  EXPECT_EQ(c.shells, 1);
  EXPECT_EQ(c.euler, 2);
}

TEST(MeshSolid, EdgeOnlyContactIsBridgedIntoOneManifoldShell) {
  // Two cubes sharing only an edge: a naive boundary would have an edge used by four faces.
  Solid s;
  s.add.push_back(box({0, 0, 0}, {2, 2, 2}));
  s.add.push_back(box({2, 2, 0}, {2, 2, 2}));
  const Mesh m = meshSolid(s);
  const MeshCheck c = checkMesh(m);
  EXPECT_TRUE(c.closedManifold()) << c.describe();
  EXPECT_EQ(c.nonManifoldEdges, 0);
  EXPECT_EQ(c.shells, 1);
  EXPECT_GT(signedVolume(m), 16.0 - 1e-9);  // both cubes kept, bridge added
}

TEST(MeshSolid, VertexOnlyContactIsBridged) {
  Solid s;
  s.add.push_back(box({0, 0, 0}, {2, 2, 2}));
  s.add.push_back(box({2, 2, 2}, {2, 2, 2}));
  const MeshCheck c = checkMesh(meshSolid(s));
  EXPECT_TRUE(c.closedManifold()) << c.describe();
  EXPECT_EQ(c.shells, 1);
  EXPECT_EQ(c.euler, 2);
}

TEST(MeshSolid, TiltedBoxIsStaircasedWithinThePitch) {
  const double pitch = 0.5;
  const Matrix3d r = Eigen::AngleAxisd(std::numbers::pi / 5, Vector3d::UnitY()).toRotationMatrix();
  Solid s;
  s.add.push_back(box({0, 0, 0}, {20, 20, 20}));
  s.add.push_back(box({20, 0, 0}, {30, 6, 6}, r));  // smaller and tilted: the aligned cube sets the frame
  const Mesh m = meshSolid(s, {pitch, 30'000'000});
  const MeshCheck c = checkMesh(m);
  EXPECT_TRUE(c.closedManifold()) << c.describe();
  EXPECT_EQ(c.shells, 1);
  // Truth by a second method: the union is cube + bar − (bar ∩ cube), the intersection counted on a 0.1 mm
  // grid of sample points in the bar's own frame. A centre-sampled staircase misplaces at most a half pitch
  // layer over the bar's surface.
  const double step = 0.1;
  long long inside = 0;
  for (double x = -15 + step / 2; x < 15; x += step) {
    for (double y = -3 + step / 2; y < 3; y += step) {
      for (double z = -3 + step / 2; z < 3; z += step) {
        const Vector3d p = Vector3d(20, 0, 0) + r * Vector3d(x, y, z);
        if (p.cwiseAbs().maxCoeff() < 10) ++inside;
      }
    }
  }
  const double bar = 30 * 6 * 6, barSurface = 2 * (30 * 6 * 2 + 36);
  const double truth = 8000.0 + bar - static_cast<double>(inside) * step * step * step;
  EXPECT_LT(std::abs(signedVolume(m) - truth), 0.5 * pitch * barSurface) << "truth " << truth;
  EXPECT_GT(signedVolume(m), 8000.0);
}

TEST(MeshSolid, TiltedOnlySolidIsMeshedExactlyInItsOwnFrame) {
  const Matrix3d r = Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Solid s;
  s.add.push_back(box({5, 5, 5}, {10, 4, 2}, r));
  const Mesh m = meshSolid(s);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(m), 80.0, test::kTight);
}

TEST(MeshSolid, EmptySolidIsAnError) {
  EXPECT_THROW(meshSolid(Solid{}), Error);
  Solid s;
  s.add.push_back(box({0, 0, 0}, {1, 1, 1}));
  s.cut.push_back(box({0, 0, 0}, {2, 2, 2}));
  EXPECT_THROW(meshSolid(s), Error);
}

TEST(CheckMesh, DetectsOpenAndMisorientedMeshes) {
  Solid s;
  s.add.push_back(box({0, 0, 0}, {1, 1, 1}));
  Mesh open = meshSolid(s);
  open.triangles.pop_back();
  EXPECT_FALSE(checkMesh(open).closedManifold());
  EXPECT_EQ(checkMesh(open).boundaryEdges, 3);
  Mesh flipped = meshSolid(s);
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_FALSE(checkMesh(flipped).closedManifold());
  EXPECT_GT(checkMesh(flipped).misorientedEdges, 0);
}

TEST(WriteStl, BinaryFileHasOneFacetPerTriangleAndOutwardNormals) {
  const auto dir = test::scratchDir("export-mesh-stl");
  Solid s;
  s.add.push_back(box({0, 0, 0}, {10, 10, 10}));
  s.add.push_back(box({10, 0, 0}, {10, 4, 4}));
  const Mesh m = meshSolid(s);
  writeStl(dir / "a.stl", m, "a");
  const auto facets = test::readBinaryStl(dir / "a.stl");
  EXPECT_EQ(facets.size(), m.triangles.size());
  test::expectClosedSolid(dir / "a.stl");
  const auto t = test::topology(facets);
  EXPECT_NEAR(t.volume, 1000.0 + 10 * 16, 1e-3);  // the bar touches the cube face, no overlap
  test::expectAdmeshClean(dir / "a.stl");
}

TEST(WriteObj, WritesOneObjectPerMesh) {
  const auto dir = test::scratchDir("export-mesh-obj");
  Solid s;
  s.add.push_back(box({0, 0, 0}, {1, 1, 1}));
  const Mesh m = meshSolid(s);
  Mesh moved = m;
  moved.transform(Eigen::Isometry3d(Eigen::Translation3d(5, 0, 0)));
  writeObj(dir / "a.obj", {{"first", m}, {"second", moved}});
  std::ifstream in(dir / "a.obj");
  std::string line;
  int v = 0, f = 0, o = 0;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("f ", 0) == 0) ++f;
    if (line.rfind("o ", 0) == 0 || line.rfind("g ", 0) == 0) ++o;
  }
  EXPECT_EQ(f, 24);
  EXPECT_GE(v, 16);
  EXPECT_GE(o, 2);
}

}  // namespace
}  // namespace recolab::exporter

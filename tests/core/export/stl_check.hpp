// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Independent checks of exported STL files for the export tests: a binary STL reader, vertex welding on
// exact float coordinates (what a slicer or admesh does first), and the topology of the welded mesh. None
// of this uses the exporter's own checkMesh, so a bug there cannot hide a bad file.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

namespace recolab::test {

struct StlFacet {
  std::array<float, 3> normal;
  std::array<std::array<float, 3>, 3> v;
};

/// Reads a binary STL; fails the test (and returns empty) if the size does not match the facet count.
inline std::vector<StlFacet> readBinaryStl(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 84) {
    ADD_FAILURE() << file << ": too short for a binary STL (" << bytes.size() << " bytes)";
    return {};
  }
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  if (bytes.size() != 84 + 50ull * n) {
    ADD_FAILURE() << file << ": " << bytes.size() << " bytes but the header announces " << n << " facets";
    return {};
  }
  std::vector<StlFacet> facets(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + 84 + 50ull * i;
    std::memcpy(facets[i].normal.data(), p, 12);
    for (int k = 0; k < 3; ++k)
      std::memcpy(facets[i].v[static_cast<std::size_t>(k)].data(), p + 12 + 12 * k, 12);
  }
  return facets;
}

struct Topology {
  std::size_t vertices = 0, edges = 0, facets = 0;
  int badEdges = 0;      // not shared by exactly two facets with opposite directions
  int degenerate = 0;    // a repeated vertex
  int wrongNormals = 0;  // stored normal disagrees with the winding
  int shells = 0;
  long long euler = 0;  // V - E + F
  double volume = 0.0;  // mm^3, signed
  std::array<double, 3> min{}, max{};
};

inline Topology topology(const std::vector<StlFacet>& facets) {
  Topology t;
  t.facets = facets.size();
  std::map<std::array<float, 3>, int> ids;
  std::vector<std::array<double, 3>> pts;
  std::vector<std::array<int, 3>> tris;
  for (const auto& f : facets) {
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const auto& v = f.v[static_cast<std::size_t>(k)];
      auto [it, inserted] = ids.try_emplace(v, static_cast<int>(pts.size()));
      if (inserted) pts.push_back({v[0], v[1], v[2]});
      tri[static_cast<std::size_t>(k)] = it->second;
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) ++t.degenerate;
    tris.push_back(tri);
    const auto& a = pts[static_cast<std::size_t>(tri[0])];
    const auto& b = pts[static_cast<std::size_t>(tri[1])];
    const auto& c = pts[static_cast<std::size_t>(tri[2])];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len > 0) {
      const double dot = (nx * f.normal[0] + ny * f.normal[1] + nz * f.normal[2]) / len;
      if (dot < 0.99) ++t.wrongNormals;
    }
    t.volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) /
                6.0;
  }
  t.vertices = pts.size();
  std::map<std::pair<int, int>, int> directed;
  std::vector<int> parent(pts.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const auto& tri : tris) {
    for (int k = 0; k < 3; ++k) {
      const int a = tri[static_cast<std::size_t>(k)], b = tri[static_cast<std::size_t>((k + 1) % 3)];
      ++directed[{a, b}];
      parent[static_cast<std::size_t>(find(a))] = find(b);
    }
  }
  std::map<std::pair<int, int>, bool> undirected;
  for (const auto& [e, n] : directed) {
    const auto key = std::minmax(e.first, e.second);
    if (undirected.count(key)) continue;
    undirected[key] = true;
    const auto fwd = directed.find({key.first, key.second});
    const auto back = directed.find({key.second, key.first});
    const int nf = fwd == directed.end() ? 0 : fwd->second, nb = back == directed.end() ? 0 : back->second;
    if (nf != 1 || nb != 1) ++t.badEdges;
  }
  t.edges = undirected.size();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (find(static_cast<int>(i)) == static_cast<int>(i)) ++t.shells;
    for (int d = 0; d < 3; ++d) {
      const auto du = static_cast<std::size_t>(d);
      t.min[du] = i == 0 ? pts[i][du] : std::min(t.min[du], pts[i][du]);
      t.max[du] = i == 0 ? pts[i][du] : std::max(t.max[du], pts[i][du]);
    }
  }
  t.euler =
      static_cast<long long>(t.vertices) - static_cast<long long>(t.edges) + static_cast<long long>(t.facets);
  return t;
}

/// Expects one closed, consistently oriented, outward, genus-0 shell (if `genusZero`).
inline void expectClosedSolid(const std::filesystem::path& file, bool genusZero = true) {
  SCOPED_TRACE(file.string());
  const Topology t = topology(readBinaryStl(file));
  EXPECT_GT(t.facets, 0u);
  EXPECT_EQ(t.degenerate, 0);
  EXPECT_EQ(t.badEdges, 0) << "edges not shared by exactly two oppositely oriented facets";
  EXPECT_EQ(t.wrongNormals, 0);
  EXPECT_EQ(t.shells, 1);
  EXPECT_GT(t.volume, 0.0);
  if (genusZero) {
    EXPECT_EQ(t.euler, 2);
  }
}

inline bool haveProgram(const std::string& name) {
  return std::system(("command -v " + name + " > /dev/null 2>&1").c_str()) == 0;
}

/// Output of a shell command (stdout and stderr), and its exit status.
inline std::pair<int, std::string> runCommand(const std::string& command) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return {-1, ""};
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {status, out};
}

/// Runs admesh (when installed) and expects a clean report: nothing to fix, `parts` parts (one unless the
/// caller knows of loose pieces), positive volume.
inline void expectAdmeshClean(const std::filesystem::path& file, int parts = 1) {
  if (!haveProgram("admesh")) return;
  SCOPED_TRACE("admesh " + file.string());
  const auto [status, out] = runCommand("admesh '" + file.string() + "'");
  ASSERT_EQ(status, 0) << out;
  // "Label   :   value": the number after the first colon following the label (std::regex is avoided: GCC
  // 12 warns inside it under the sanitizer build).
  auto number = [&](const std::string& label) {
    const auto at = out.find(label);
    const auto colon = at == std::string::npos ? std::string::npos : out.find(':', at + label.size());
    if (colon == std::string::npos) {
      ADD_FAILURE() << "admesh output has no '" << label << "':\n" << out;
      return -1.0;
    }
    return std::strtod(out.c_str() + colon + 1, nullptr);
  };
  for (const char* zero : {"Degenerate facets", "Edges fixed", "Facets removed", "Facets added",
                           "Facets reversed", "Backwards edges", "Normals fixed"}) {
    EXPECT_EQ(number(zero), 0.0) << zero << "\n" << out;
  }
  EXPECT_EQ(number("Number of parts"), static_cast<double>(parts)) << out;
  EXPECT_GT(number("Volume"), 0.0) << out;
}

}  // namespace recolab::test

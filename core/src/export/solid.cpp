// SPDX-License-Identifier: GPL-3.0-or-later
// Meshing a union of boxes (minus cuts) into one closed manifold surface on a rectilinear grid.
//
// Why a grid: the boundary faces of a set of grid cells share their vertices by construction, so the
// surface has no T-junctions or cracks, and once the cell set is well-composed (no two filled cells
// touching only along an edge or at a vertex, and likewise for empty cells) every edge of it belongs to
// exactly two faces. Grid planes at the faces of the aligned boxes make those boxes exact; only boxes
// at other angles (the tilted bar and slot of a parametric joint) are sampled at the lattice pitch.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "recolab/common/error.hpp"
#include "recolab/export/mesh.hpp"

namespace recolab::exporter {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kAxisEps = 1e-9;    // rotation entries this close to 0 or ±1 are exact
constexpr double kSnap = 1e-6;       // mm: aligned box faces are rounded to this grid
constexpr double kMergeEps = 1e-4;   // mm: face planes closer than this are one plane
constexpr double kInsideEps = 1e-7;  // mm: slack of the cell-centre inside test
constexpr double kLatticeKeepOut =
    0.25;  // lattice lines closer than this × pitch to an exact plane are dropped
constexpr int kMaxPitchDoublings = 6;

double snap(double v) {
  return std::round(v / kSnap) * kSnap;
}

// True if `m` is a signed permutation matrix (up to kAxisEps); snaps it in place.
bool snapAxes(Matrix3d& m) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const double a = std::abs(m(r, c));
      if (a < kAxisEps)
        m(r, c) = 0.0;
      else if (std::abs(a - 1.0) < kAxisEps)
        m(r, c) = m(r, c) > 0 ? 1.0 : -1.0;
      else
        return false;
    }
  }
  return true;
}

struct GridBox {
  Vector3d center;
  Matrix3d axes;
  Vector3d half;
  Vector3d lo, hi;  // bounds in the meshing frame
  bool aligned = false;
};

GridBox toGrid(const SolidBox& b, const Matrix3d& frame) {
  GridBox g;
  g.center = frame.transpose() * b.center;
  g.axes = frame.transpose() * b.axes;
  g.half = b.halfExtents;
  g.aligned = snapAxes(g.axes);
  const Vector3d ext = g.axes.cwiseAbs() * g.half;
  g.lo = g.center - ext;
  g.hi = g.center + ext;
  if (g.aligned) {
    for (int d = 0; d < 3; ++d) {
      g.lo[d] = snap(g.lo[d]);
      g.hi[d] = snap(g.hi[d]);
    }
  }
  return g;
}

double volume(const SolidBox& b) {
  return 8.0 * b.halfExtents.prod();
}

// The meshing frame: the frame (among the identity and every add box's axes) in which the largest volume
// of boxes is axis-aligned, so the fewest faces are staircased.
Matrix3d chooseFrame(const Solid& solid) {
  std::vector<Matrix3d> candidates{Matrix3d::Identity()};
  for (const auto& b : solid.add) candidates.push_back(b.axes);
  Matrix3d best = Matrix3d::Identity();
  double bestScore = -1.0;
  for (const auto& c : candidates) {
    double score = 0.0;
    for (const auto& b : solid.add) {
      Matrix3d a = c.transpose() * b.axes;
      if (snapAxes(a)) score += volume(b);
    }
    // Strictly better only, so the identity wins ties and results do not depend on box order.
    if (score > bestScore * (1.0 + 1e-12) + 1e-12) {
      bestScore = score;
      best = c;
    }
  }
  return best;
}

// Grid coordinates along one axis.
std::vector<double> axisCoordinates(const std::vector<GridBox>& adds, const std::vector<GridBox>& cuts, int d,
                                    double lo, double hi, double pitch) {
  std::vector<double> exact{lo, hi};
  std::vector<double> lattice;
  auto consider = [&](const GridBox& b) {
    if (b.hi[d] <= lo || b.lo[d] >= hi) return;
    if (b.aligned) {
      exact.push_back(std::clamp(b.lo[d], lo, hi));
      exact.push_back(std::clamp(b.hi[d], lo, hi));
    } else {
      const auto k0 = static_cast<long long>(std::floor(std::max(b.lo[d], lo) / pitch));
      const auto k1 = static_cast<long long>(std::ceil(std::min(b.hi[d], hi) / pitch));
      for (long long k = k0; k <= k1; ++k) {
        const double v = static_cast<double>(k) * pitch;
        if (v > lo && v < hi) lattice.push_back(v);
      }
    }
  };
  for (const auto& b : adds) consider(b);
  for (const auto& b : cuts) consider(b);
  std::sort(exact.begin(), exact.end());
  std::vector<double> planes;
  for (double v : exact) {
    if (planes.empty() || v - planes.back() > kMergeEps) planes.push_back(v);
  }
  std::sort(lattice.begin(), lattice.end());
  lattice.erase(std::unique(lattice.begin(), lattice.end()), lattice.end());
  std::vector<double> out = planes;
  for (double v : lattice) {
    const auto it = std::lower_bound(planes.begin(), planes.end(), v);
    double gap = 1e300;
    if (it != planes.end()) gap = std::min(gap, *it - v);
    if (it != planes.begin()) gap = std::min(gap, v - *(it - 1));
    if (gap > kLatticeKeepOut * pitch) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

class Grid {
 public:
  Grid(std::vector<double> x, std::vector<double> y, std::vector<double> z)
      : c_{std::move(x), std::move(y), std::move(z)} {
    for (int d = 0; d < 3; ++d) n_[d] = static_cast<long long>(c_[d].size()) - 1;
    cells_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), 0);
  }

  long long n(int d) const { return n_[d]; }
  double coord(int d, long long i) const { return c_[d][static_cast<std::size_t>(i)]; }
  std::size_t index(long long i, long long j, long long k) const {
    return static_cast<std::size_t>((k * n_[1] + j) * n_[0] + i);
  }
  std::uint8_t& at(long long i, long long j, long long k) { return cells_[index(i, j, k)]; }
  std::uint8_t get(long long i, long long j, long long k) const {
    if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) return 0;
    return cells_[index(i, j, k)];
  }

  // Sets every cell whose centre lies in `b` to `value`.
  void paint(const GridBox& b, std::uint8_t value) {
    long long r0[3], r1[3];
    for (int d = 0; d < 3; ++d) {
      const auto& c = c_[d];
      // First cell whose upper plane is above b.lo, last cell whose lower plane is below b.hi.
      r0[d] = static_cast<long long>(std::upper_bound(c.begin(), c.end(), b.lo[d]) - c.begin()) - 1;
      r1[d] = static_cast<long long>(std::lower_bound(c.begin(), c.end(), b.hi[d]) - c.begin());
      r0[d] = std::max<long long>(r0[d], 0);
      r1[d] = std::min<long long>(r1[d], n_[d]);
    }
    const Matrix3d rt = b.axes.transpose();
    for (long long k = r0[2]; k < r1[2]; ++k) {
      for (long long j = r0[1]; j < r1[1]; ++j) {
        for (long long i = r0[0]; i < r1[0]; ++i) {
          const Vector3d p{centre(0, i), centre(1, j), centre(2, k)};
          const Vector3d q = rt * (p - b.center);
          if ((q.cwiseAbs() - b.half).maxCoeff() <= kInsideEps) at(i, j, k) = value;
        }
      }
    }
  }

  // Fills cells until no critical configuration is left (see the file comment). Returns cells filled.
  long long makeWellComposed() {
    long long filled = 0;
    bool changed = true;
    while (changed) {
      changed = false;
      // Edge configurations: the four cells around every interior grid edge.
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, e = (a + 2) % 3;  // window spans a and b, e runs along the edge
        long long idx[3];
        for (idx[e] = 0; idx[e] < n_[e]; ++idx[e]) {
          for (idx[b] = 0; idx[b] + 1 < n_[b]; ++idx[b]) {
            for (idx[a] = 0; idx[a] + 1 < n_[a]; ++idx[a]) {
              long long p[3] = {idx[0], idx[1], idx[2]};
              auto cell = [&](int da, int db) -> std::uint8_t& {
                long long q[3] = {p[0], p[1], p[2]};
                q[a] += da;
                q[b] += db;
                return at(q[0], q[1], q[2]);
              };
              const bool c00 = cell(0, 0), c10 = cell(1, 0), c01 = cell(0, 1), c11 = cell(1, 1);
              if (c00 && c11 && !c10 && !c01) {
                cell(1, 0) = 1;
                ++filled;
                changed = true;
              } else if (c10 && c01 && !c00 && !c11) {
                cell(0, 0) = 1;
                ++filled;
                changed = true;
              }
            }
          }
        }
      }
      // Vertex configurations: the eight cells around every interior grid vertex.
      for (long long k = 0; k + 1 < n_[2]; ++k) {
        for (long long j = 0; j + 1 < n_[1]; ++j) {
          for (long long i = 0; i + 1 < n_[0]; ++i) {
            int count = 0, mask = 0;
            for (int v = 0; v < 8; ++v) {
              if (at(i + (v & 1), j + ((v >> 1) & 1), k + ((v >> 2) & 1))) {
                ++count;
                mask |= 1 << v;
              }
            }
            int target = -1;
            if (count == 2) {
              for (int v = 0; v < 8; ++v) {
                if (mask == ((1 << v) | (1 << (7 - v)))) target = v ^ 1;  // bridge the antipodal pair
              }
            } else if (count == 6) {
              for (int v = 0; v < 8; ++v) {
                if ((~mask & 0xff) == ((1 << v) | (1 << (7 - v)))) target = v;  // close one antipodal hole
              }
            }
            if (target >= 0) {
              at(i + (target & 1), j + ((target >> 1) & 1), k + ((target >> 2) & 1)) = 1;
              ++filled;
              changed = true;
            }
          }
        }
      }
    }
    return filled;
  }

  bool empty() const { return std::find(cells_.begin(), cells_.end(), 1) == cells_.end(); }

  // Boundary faces of the filled cells, outward, with shared vertices.
  Mesh surface() const {
    Mesh mesh;
    std::unordered_map<std::uint64_t, int> vertexOf;
    auto vertex = [&](long long i, long long j, long long k) {
      const std::uint64_t key = static_cast<std::uint64_t>((k * (n_[1] + 1) + j) * (n_[0] + 1) + i);
      const auto [it, inserted] = vertexOf.try_emplace(key, static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.emplace_back(coord(0, i), coord(1, j), coord(2, k));
      return it->second;
    };
    for (long long k = 0; k < n_[2]; ++k) {
      for (long long j = 0; j < n_[1]; ++j) {
        for (long long i = 0; i < n_[0]; ++i) {
          if (!get(i, j, k)) continue;
          const long long cell[3] = {i, j, k};
          for (int d = 0; d < 3; ++d) {
            for (int s = -1; s <= 1; s += 2) {
              long long nb[3] = {i, j, k};
              nb[d] += s;
              if (get(nb[0], nb[1], nb[2])) continue;
              // Face on the plane cell[d] + (s > 0); corners counter-clockwise about +d (axes b, c cyclic).
              const int b = (d + 1) % 3, c = (d + 2) % 3;
              const long long plane = cell[d] + (s > 0 ? 1 : 0);
              const long long bc[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
              int ids[4];
              for (int q = 0; q < 4; ++q) {
                long long node[3];
                node[d] = plane;
                node[b] = cell[b] + bc[q][0];
                node[c] = cell[c] + bc[q][1];
                ids[q] = vertex(node[0], node[1], node[2]);
              }
              if (s > 0) {
                mesh.triangles.push_back({ids[0], ids[1], ids[2]});
                mesh.triangles.push_back({ids[0], ids[2], ids[3]});
              } else {
                mesh.triangles.push_back({ids[0], ids[2], ids[1]});
                mesh.triangles.push_back({ids[0], ids[3], ids[2]});
              }
            }
          }
        }
      }
    }
    return mesh;
  }

 private:
  double centre(int d, long long i) const {
    return 0.5 * (c_[d][static_cast<std::size_t>(i)] + c_[d][static_cast<std::size_t>(i + 1)]);
  }

  std::vector<double> c_[3];
  long long n_[3];
  std::vector<std::uint8_t> cells_;
};

}  // namespace

Mesh meshSolid(const Solid& solid, const MeshingOptions& options) {
  if (solid.add.empty()) throw Error("cannot mesh an empty solid");
  if (!(options.pitch > 0.0)) throw Error("meshing pitch must be positive");
  const Matrix3d frame = chooseFrame(solid);
  std::vector<GridBox> adds, cuts;
  for (const auto& b : solid.add) {
    if (b.halfExtents.minCoeff() > 0.0) adds.push_back(toGrid(b, frame));
  }
  for (const auto& b : solid.cut) {
    if (b.halfExtents.minCoeff() > 0.0) cuts.push_back(toGrid(b, frame));
  }
  if (adds.empty()) throw Error("cannot mesh a solid whose boxes are all empty");
  Vector3d lo = adds.front().lo, hi = adds.front().hi;
  for (const auto& b : adds) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  double pitch = options.pitch;
  for (int attempt = 0; attempt <= kMaxPitchDoublings; ++attempt, pitch *= 2.0) {
    std::vector<double> axes[3];
    double cells = 1.0;
    for (int d = 0; d < 3; ++d) {
      axes[d] = axisCoordinates(adds, cuts, d, lo[d], hi[d], pitch);
      cells *= static_cast<double>(axes[d].size() - 1);
    }
    if (cells > static_cast<double>(options.maxCells)) continue;
    Grid grid(std::move(axes[0]), std::move(axes[1]), std::move(axes[2]));
    for (const auto& b : adds) grid.paint(b, 1);
    for (const auto& b : cuts) grid.paint(b, 0);
    grid.makeWellComposed();
    if (grid.empty()) throw Error("solid is empty after its cuts");
    Mesh mesh = grid.surface();
    for (auto& v : mesh.vertices) v = frame * v;
    return mesh;
  }
  throw Error("solid too large to mesh within " + std::to_string(options.maxCells) + " grid cells");
}

}  // namespace recolab::exporter

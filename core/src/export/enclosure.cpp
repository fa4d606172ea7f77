// SPDX-License-Identifier: GPL-3.0-or-later
// The core's free space, measured on a voxel grid, and the electronics that would go in it.

#include "recolab/export/enclosure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/export/designs.hpp"

namespace recolab::exporter {

namespace {

using Eigen::Vector3d;

std::string mm(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v;
  return s.str();
}

std::string dims(const Vector3d& v) {
  return mm(v.x()) + " × " + mm(v.y()) + " × " + mm(v.z()) + " mm";
}

Vector3d sortedDesc(Vector3d v) {
  std::sort(v.data(), v.data() + 3, std::greater<>());
  return v;
}

}  // namespace

Bounds freeBoxAtCentre(const Mesh& mesh, double voxelMm) {
  const Bounds b = bounds(mesh);
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1, static_cast<int>(std::ceil((b.max[a] - b.min[a]) / voxelMm)));
  auto index = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(n[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n[0]) +
           static_cast<std::size_t>(i);
  };
  std::vector<char> solid(static_cast<std::size_t>(n[0]) * n[1] * n[2], 0);
  auto centre = [&](int a, int i) { return b.min[a] + (i + 0.5) * voxelMm; };
  // The vertical lines are nudged off the voxel centres by a tiny amount, so that none passes exactly
  // through a vertex or along an edge of the mesh (which would count a crossing twice).
  const double nudgeX = 1.234567e-6 * voxelMm, nudgeY = 2.718281e-6 * voxelMm;
  // Crossings of each vertical line (x, y) with the triangles, then inside between pairs.
  std::vector<std::vector<double>> crossings(static_cast<std::size_t>(n[0]) * n[1]);
  for (const auto& t : mesh.triangles) {
    const Vector3d& p = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vector3d& q = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vector3d& r = mesh.vertices[static_cast<std::size_t>(t[2])];
    const double lo0 = std::min({p.x(), q.x(), r.x()}), hi0 = std::max({p.x(), q.x(), r.x()});
    const double lo1 = std::min({p.y(), q.y(), r.y()}), hi1 = std::max({p.y(), q.y(), r.y()});
    const int i0 = std::max(0, static_cast<int>(std::floor((lo0 - b.min.x()) / voxelMm - 0.5)));
    const int i1 = std::min(n[0] - 1, static_cast<int>(std::ceil((hi0 - b.min.x()) / voxelMm - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((lo1 - b.min.y()) / voxelMm - 0.5)));
    const int j1 = std::min(n[1] - 1, static_cast<int>(std::ceil((hi1 - b.min.y()) / voxelMm - 0.5)));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const double x = centre(0, i) + nudgeX, y = centre(1, j) + nudgeY;
        const double d = (q.y() - r.y()) * (p.x() - r.x()) + (r.x() - q.x()) * (p.y() - r.y());
        if (std::abs(d) < 1e-12) continue;
        const double l0 = ((q.y() - r.y()) * (x - r.x()) + (r.x() - q.x()) * (y - r.y())) / d;
        const double l1 = ((r.y() - p.y()) * (x - r.x()) + (p.x() - r.x()) * (y - r.y())) / d;
        const double l2 = 1.0 - l0 - l1;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        crossings[static_cast<std::size_t>(j) * n[0] + i].push_back(l0 * p.z() + l1 * q.z() + l2 * r.z());
      }
    }
  }
  for (int j = 0; j < n[1]; ++j) {
    for (int i = 0; i < n[0]; ++i) {
      auto& c = crossings[static_cast<std::size_t>(j) * n[0] + i];
      std::sort(c.begin(), c.end());
      for (std::size_t e = 0; e + 1 < c.size(); e += 2) {
        for (int k = 0; k < n[2]; ++k) {
          const double z = centre(2, k);
          if (z > c[e] && z < c[e + 1]) solid[index(i, j, k)] = 1;
        }
      }
    }
  }
  std::array<int, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = n[a] / 2;
  if (solid[index(lo[0], lo[1], lo[2])]) throw Error("freeBoxAtCentre: the centre of the mesh is solid");
  // Is the layer just outside side (axis a, direction dir) of the box empty?
  auto layerEmpty = [&](int a, int dir) {
    const int at = dir < 0 ? lo[a] - 1 : hi[a] + 1;
    if (at < 0 || at >= n[a]) return false;
    std::array<int, 3> from = lo, to = hi;
    from[a] = to[a] = at;
    for (int k = from[2]; k <= to[2]; ++k)
      for (int j = from[1]; j <= to[1]; ++j)
        for (int i = from[0]; i <= to[0]; ++i)
          if (solid[index(i, j, k)]) return false;
    return true;
  };
  std::array<bool, 6> open{};
  open.fill(true);
  for (bool grew = true; grew;) {
    grew = false;
    for (int side = 0; side < 6; ++side) {
      if (!open[side]) continue;
      const int a = side / 2, dir = side % 2 ? 1 : -1;
      if (layerEmpty(a, dir)) {
        (dir < 0 ? lo[a] : hi[a]) += dir;
        grew = true;
      } else {
        open[side] = false;
      }
    }
  }
  Bounds out;
  for (int a = 0; a < 3; ++a) {
    out.min[a] = b.min[a] + lo[a] * voxelMm;
    out.max[a] = b.min[a] + (hi[a] + 1) * voxelMm;
  }
  return out;
}

std::vector<Component> coreElectronics() {
  return {
      {"Arduino Leonardo (ATmega32U4)", Vector3d(68.6, 53.3, 12.0),
       "board outline 68.6 × 53.3 mm (Arduino's Leonardo documentation); about 12 mm high with the USB and "
       "power "
       "jacks"},
      {"MPU-6050 IMU breakout (GY-521)", Vector3d(21.0, 16.0, 3.0),
       "the common GY-521 board, about 21 × 16 mm, 3 mm with its parts (without pin headers)"},
      {"battery: 4 × AAA NiMH, 4.8 V", Vector3d(44.5, 42.0, 10.5),
       "four AAA cells side by side (IEC R03: 10.5 mm diameter, 44.5 mm long)"},
  };
}

bool fitsIn(const Vector3d& size, const Vector3d& space) {
  return (sortedDesc(size).array() <= sortedDesc(space).array()).all();
}

ElectronicsFit coreElectronicsFit() {
  const Mesh core = readMesh(dataFile(std::string(kRobogenPartsDir) + "/Core_FDM.stl"));
  const Bounds free = freeBoxAtCentre(core);
  const Bounds outside = bounds(core);
  ElectronicsFit fit;
  fit.cavityMm = sortedDesc(free.max - free.min);
  fit.outsideMm = sortedDesc(outside.max - outside.min);
  fit.allFit = true;
  std::ostringstream s;
  s << "RoboGen's printed core (Core_FDM.stl) is " << dims(fit.outsideMm)
    << " outside; the free space inside "
    << "it, measured on its mesh (largest box grown from the centre, 0.25 mm voxels), is "
    << dims(fit.cavityMm) << ".";
  std::string fitting, notFitting;
  for (const auto& c : coreElectronics()) {
    const bool ok = fitsIn(c.sizeMm, fit.cavityMm);
    fit.components.push_back({c, ok});
    fit.allFit = fit.allFit && ok;
    (ok ? fitting : notFitting) += (ok ? fitting : notFitting).empty() ? "" : "; ";
    (ok ? fitting : notFitting) += c.name + " (" + dims(c.sizeMm) + ")";
  }
  if (!fitting.empty()) s << " Fits inside: " << fitting << ".";
  if (!notFitting.empty()) {
    s << " Does not fit: " << notFitting
      << ". So the core holds the IMU only where it fits, and the Leonardo and the battery ride in a "
         "separate "
         "enclosure strapped on top of the core: a tray at least 69 × 54 mm (the board) over the core's 41 × "
         "41 mm "
         "top, battery underneath the board; keep the IMU inside the core, flat and with its x axis along "
         "the "
         "core's +x (forward). The simulator counts the electronics' 34.3 g in the core; the tray adds its "
         "own "
         "mass, which it does not.";
  }
  fit.statement = s.str();
  return fit;
}

}  // namespace recolab::exporter

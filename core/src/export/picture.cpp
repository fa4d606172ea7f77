// SPDX-License-Identifier: GPL-3.0-or-later
// Orthographic SVG pictures of placed meshes: back faces culled, far triangles first, flat shading.

#include "recolab/export/picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

namespace recolab::exporter {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kAmbient = 0.35;  // share of the colour seen on faces turned away from the light

// Screen coordinates with 0.1 px resolution: small files, no visible steps.
std::string coord(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  std::string s = buf;
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  if (s == "-0") s = "0";
  return s;
}

std::string hexColour(const Vector3d& rgb) {
  char buf[8];
  auto c = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c(rgb.x()), c(rgb.y()), c(rgb.z()));
  return buf;
}

std::string vec(const Vector3d& v) {
  std::ostringstream s;
  s.precision(9);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

}  // namespace

std::string escapeMarkup(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Vector2d View::project(const Vector3d& p) const {
  return {offset.x() + scale * p.dot(right), offset.y() - scale * p.dot(up)};
}

View fitView(const std::vector<Vector3d>& scene, int maxWidthPx, int maxHeightPx, int marginPx) {
  View v;
  const double az = kViewAzimuthDeg * std::numbers::pi / 180.0,
               el = kViewElevationDeg * std::numbers::pi / 180.0;
  v.toViewer = Vector3d(std::cos(az) * std::cos(el), std::sin(az) * std::cos(el), std::sin(el));
  v.right = Vector3d::UnitZ().cross(v.toViewer).normalized();
  v.up = v.toViewer.cross(v.right);
  Vector2d lo(0, 0), hi(0, 0);
  bool first = true;
  for (const auto& p : scene) {
    const Vector2d q(p.dot(v.right), -p.dot(v.up));
    lo = first ? q : Vector2d(lo.cwiseMin(q));
    hi = first ? q : Vector2d(hi.cwiseMax(q));
    first = false;
  }
  const Vector2d size = (hi - lo).cwiseMax(Vector2d(1e-6, 1e-6));
  v.scale = std::min((maxWidthPx - 2.0 * marginPx) / size.x(), (maxHeightPx - 2.0 * marginPx) / size.y());
  v.widthPx = static_cast<int>(std::ceil(size.x() * v.scale + 2.0 * marginPx));
  v.heightPx = static_cast<int>(std::ceil(size.y() * v.scale + 2.0 * marginPx));
  v.offset = Vector2d(marginPx, marginPx) - v.scale * lo;
  return v;
}

namespace {

struct Face {
  double depth;  // centroid's distance towards the viewer
  std::size_t object;
  std::array<Vector2d, 3> corners;
  std::array<double, 3> cornerDepth;
  int shade;  // 0 .. kShades − 1
};

// Marks the faces that own at least one sample of a depth buffer (kVisibilitySamples per pixel and axis).
std::vector<char> visibleFaces(const std::vector<Face>& faces, const View& view) {
  const int w = view.widthPx * kVisibilitySamples, h = view.heightPx * kVisibilitySamples;
  std::vector<double> depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                            -std::numeric_limits<double>::infinity());
  std::vector<int> owner(depth.size(), -1);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::array<Vector2d, 3> p;
    for (int k = 0; k < 3; ++k)
      p[static_cast<std::size_t>(k)] = faces[f].corners[static_cast<std::size_t>(k)] * kVisibilitySamples;
    const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vector2d q(x + 0.5, y + 0.5);
        auto edge = [&](const Vector2d& a, const Vector2d& b) {
          return ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x()) / area;
        };
        const double l0 = edge(p[1], p[2]), l1 = edge(p[2], p[0]), l2 = edge(p[0], p[1]);
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        const double d =
            l0 * faces[f].cornerDepth[0] + l1 * faces[f].cornerDepth[1] + l2 * faces[f].cornerDepth[2];
        const std::size_t i =
            static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
        if (d > depth[i]) {
          depth[i] = d;
          owner[i] = static_cast<int>(f);
        }
      }
    }
  }
  std::vector<char> visible(faces.size(), 0);
  for (int o : owner)
    if (o >= 0) visible[static_cast<std::size_t>(o)] = 1;
  return visible;
}

}  // namespace

std::string renderSvg(const View& view, const std::vector<PictureObject>& objects,
                      const std::vector<PictureLine>& lines, const std::string& title) {
  const Vector3d light = (0.3 * view.right + 0.6 * view.up + 0.75 * view.toViewer).normalized();
  std::vector<Face> faces;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const Mesh& m = *objects[o].mesh;
    for (const auto& t : m.triangles) {
      const Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
      const Vector3d& b = m.vertices[static_cast<std::size_t>(t[1])];
      const Vector3d& c = m.vertices[static_cast<std::size_t>(t[2])];
      const Vector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      if (!(len > 0.0) || n.dot(view.toViewer) < 0.0) continue;  // degenerate or facing away
      const double lit = std::max(0.0, n.dot(light) / len);
      faces.push_back({(a + b + c).dot(view.toViewer) / 3.0,
                       o,
                       {view.project(a), view.project(b), view.project(c)},
                       {a.dot(view.toViewer), b.dot(view.toViewer), c.dot(view.toViewer)},
                       std::min(kShades - 1, static_cast<int>(lit * kShades))});
    }
  }
  std::stable_sort(faces.begin(), faces.end(),
                   [](const Face& x, const Face& y) { return x.depth < y.depth; });
  const std::vector<char> visible = visibleFaces(faces, view);

  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << view.widthPx << "\" height=\"" << view.heightPx
    << "\" viewBox=\"0 0 " << view.widthPx << ' ' << view.heightPx << "\" data-scale=\""
    << std::setprecision(12) << view.scale << "\" data-offset=\"" << view.offset.x() << ' ' << view.offset.y()
    << "\" data-right=\"" << vec(view.right) << "\" data-up=\"" << vec(view.up) << "\">\n<title>"
    << escapeMarkup(title) << "</title>\n";
  // One CSS class per object colour and shade: "c<object>-<shade>" (objects of one colour share them).
  std::vector<std::string> colourClass(objects.size());
  std::vector<std::string> colours;
  s << "<style>path{stroke-width:0.4;stroke-linejoin:round}";
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const std::string key = hexColour(objects[o].rgb);
    auto it = std::find(colours.begin(), colours.end(), key);
    const std::size_t c = static_cast<std::size_t>(it - colours.begin());
    if (it == colours.end()) {
      colours.push_back(key);
      for (int k = 0; k < kShades; ++k) {
        const double shade = kAmbient + (1.0 - kAmbient) * (k + 0.5) / kShades;
        const std::string hex = hexColour(shade * objects[o].rgb);
        s << ".c" << c << '-' << k << "{fill:" << hex << ";stroke:" << hex << '}';
      }
    }
    colourClass[o] = "c" + std::to_string(c) + "-";
  }
  s << "</style>\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Face& face = faces[f];
    const PictureObject& o = objects[face.object];
    if (o.dropHidden && !visible[f]) continue;
    s << "<path class=\"" << (o.cssClass.empty() ? "" : o.cssClass + " ") << colourClass[face.object]
      << face.shade << "\" d=\"M" << coord(face.corners[0].x()) << ' ' << coord(face.corners[0].y()) << 'L'
      << coord(face.corners[1].x()) << ' ' << coord(face.corners[1].y()) << ' ' << coord(face.corners[2].x())
      << ' ' << coord(face.corners[2].y()) << "Z\"/>\n";
  }
  for (const auto& l : lines) {
    if (l.points.empty()) continue;
    s << "<path";
    if (!l.cssClass.empty()) s << " class=\"" << l.cssClass << '"';
    s << " d=\"";
    for (std::size_t i = 0; i < l.points.size(); ++i) {
      const Vector2d q = view.project(l.points[i]);
      s << (i == 0 ? 'M' : 'L') << coord(q.x()) << ' ' << coord(q.y());
    }
    s << (l.closed ? "Z" : "") << "\" fill=\"none\" stroke=\"" << l.stroke
      << "\" style=\"stroke-width:" << l.widthPx << "\" stroke-linecap=\"round\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace recolab::exporter

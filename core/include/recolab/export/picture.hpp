// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Pictures of the assembled robot without a display: an orthographic projection of placed meshes
/// drawn as SVG, one flat-shaded polygon per front-facing triangle, far triangles first (painter's
/// algorithm). Used by the assembly sheet (sheet.hpp).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "recolab/export/mesh.hpp"

namespace recolab::exporter {

/// `text` with &, <, > and " escaped, for XML and HTML text and attribute values.
std::string escapeMarkup(const std::string& text);

/// An orthographic view: screen x = offset.x + scale (p · right), screen y = offset.y − scale (p · up) (SVG's
/// y grows downwards); `toViewer` points from the scene to the eye. Robot frame, mm.
struct View {
  Eigen::Vector3d right = Eigen::Vector3d::UnitY();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d toViewer = Eigen::Vector3d::UnitX();
  double scale = 1.0;                                ///< px per mm
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< px
  int widthPx = 0, heightPx = 0;                     ///< the picture's size
  Eigen::Vector2d project(const Eigen::Vector3d& p) const;
};

/// The sheet's view direction: from the front-left and above (azimuth kViewAzimuthDeg from +x towards +y,
/// elevation kViewElevationDeg), robot +z up on the screen.
inline constexpr double kViewAzimuthDeg = 35.0;
inline constexpr double kViewElevationDeg = 30.0;
/// A view from that direction scaled so that `scene` (bounds of every vertex to show, robot frame, mm)
/// fills at most `maxWidthPx` × `maxHeightPx` with `marginPx` around it.
View fitView(const std::vector<Eigen::Vector3d>& scene, int maxWidthPx, int maxHeightPx, int marginPx);

/// One object to draw: a closed, outward-oriented mesh (robot frame, mm) in a base colour.
struct PictureObject {
  const Mesh* mesh = nullptr;
  Eigen::Vector3d rgb{0.6, 0.6, 0.6};  ///< base colour, components in [0, 1]
  std::string cssClass;                ///< class of its polygons in the SVG ("" = none)
  /// Leave out the triangles that another one hides everywhere (each triangle is tested on a grid of
  /// kVisibilitySamples per pixel with a depth buffer); false: every front-facing triangle is drawn.
  bool dropHidden = true;
};
inline constexpr int kVisibilitySamples = 2;  ///< per pixel and axis
inline constexpr int kShades = 16;            ///< brightness levels of flat shading

/// A polyline drawn over the meshes (slot outlines, arrows), robot frame, mm.
struct PictureLine {
  std::vector<Eigen::Vector3d> points;
  std::string stroke = "#d00000";
  double widthPx = 2.0;
  bool closed = false;
  std::string cssClass;
};

/// The SVG text: one path per drawn triangle, far first, its colour a CSS class (the base colour at one of
/// kShades brightnesses). The root element carries the projection (data-scale, data-offset, data-right,
/// data-up) so that a reader can map robot coordinates to the picture.
std::string renderSvg(const View& view, const std::vector<PictureObject>& objects,
                      const std::vector<PictureLine>& lines, const std::string& title);

}  // namespace recolab::exporter

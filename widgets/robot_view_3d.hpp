// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The 3D view: OpenSceneGraph rendering into a QOpenGLWidget (embedded viewer, one frame per
/// paintGL). Shows an arena and any number of robots, each posed by recorded LinkPose frames, with
/// trajectory trails. Orbit/pan with the mouse (osgGA::TrackballManipulator: left drag orbits, middle or
/// shift+left pans, right drag zooms); the wheel zooms towards the point under the cursor (wheel forward
/// zooms in). While following, the camera moves along with a point the owner sets (the robot's smoothed
/// path), keeping the user's orbit, zoom and pan.

#include <QColor>
#include <QImage>
#include <QOpenGLWidget>
#include <QPointF>
#include <QStringList>
#include <osg/ref_ptr>
#include <vector>

#include "part_look.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace osg {
class Group;
class Geometry;
class MatrixTransform;
}  // namespace osg
namespace osgViewer {
class Viewer;
class GraphicsWindowEmbedded;
}  // namespace osgViewer

namespace recolab::widgets {

struct RobotView3DRobot;  // one robot's nodes (robot_view_3d.cpp)

class RobotView3D : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit RobotView3D(QWidget* parent = nullptr);
  ~RobotView3D() override;

  void setArena(const arena::Arena& arena);
  /// Adds a robot drawn in `colour` (its core dark), standing at the arena's start; returns its index.
  int addRobot(const robot::Robot& robot, const QColor& colour);
  void clearRobots();
  int robotCount() const;
  /// Draws every robot's parts as simulated boxes or as the printed parts and servos (PartLook), keeping
  /// each robot's pose; robots added later follow it too.
  void setPartLook(PartLook look);
  PartLook partLook() const { return look_; }
  /// Parts drawn as boxes in PartLook::PrintedParts because their printed pieces cannot be made (a design
  /// file that cannot be read), one line per reason naming the parts and the file; empty if none.
  QStringList partLookProblems() const;
  /// Triangles of printed pieces drawn for robot `index` (0 when its parts are drawn as boxes, or for an
  /// unknown index).
  long long pieceTriangles(int index) const;
  /// Links of robot `index` (the size a frame of LinkPoses must have).
  int linkCount(int index) const;
  /// Poses robot `index` by one recorded frame; false (and nothing changes) if the size does not match.
  bool setLinkPoses(int index, const std::vector<sim::LinkPose>& frame);
  /// The trajectory trail of robot `index` (world points, m), drawn in its colour up to `count` points.
  void setTrail(int index, const std::vector<sim::CorePose>& points, int count);
  void setTrailCount(int index, int count);
  /// Points the camera at the whole arena from above and behind.
  void homeCamera();
  /// Points the camera at (x, y) on the floor (m), from a distance that shows a circle of `radius` m.
  void focusOn(double x, double y, double radius);
  /// Points the camera at robot `index` as it is posed now, from a distance at which it fills about half
  /// the view's height; false for an unknown index.
  bool frameRobot(int index);
  /// Follow mode: each setFollowPoint() then moves the camera by the point's displacement.
  void setFollow(bool on);
  bool follows() const { return follow_; }
  /// The point the camera follows (m, on the floor). The first call after clearRobots() only sets it.
  void setFollowPoint(double x, double y);
  /// Zooms by `factor` (< 1 closer) keeping the floor point under `position` (widget coordinates) where it
  /// is on the screen; towards the view's centre if no floor is under it.
  void zoomAt(const QPointF& position, double factor);
  /// Distance of the camera from the point it orbits (m).
  double cameraDistance() const;
  /// Where the world point (x, y, z) (m) appears in the widget (logical pixels; may lie outside it).
  QPointF project(double x, double y, double z) const;
  /// The floor point (z = 0) seen at `position` (widget coordinates); false if the ray misses the floor.
  bool floorPointAt(const QPointF& position, double* x, double* y) const;
  /// Renders the scene as the camera sees it into an offscreen image of `size` pixels (the view's aspect
  /// is not used); a null image if the view has no GL context yet (never shown).
  QImage renderImage(const QSize& size);
  /// Frames rendered so far (for tests and frame-rate measurement).
  long long framesRendered() const { return frames_; }
  /// Wall-clock seconds spent inside paintGL (OSG cull + draw submission) over all frames so far.
  double paintSeconds() const { return paintSeconds_; }

 signals:
  /// partLookProblems() changed (a switch, a robot added or removed).
  void partLookProblemsChanged(const QStringList& problems);

 protected:
  void initializeGL() override;
  void resizeGL(int width, int height) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  int osgButton(Qt::MouseButton button, Qt::KeyboardModifiers modifiers) const;
  void setProjection(int width, int height);
  void updateProblems();

  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> arenaGroup_;
  osg::ref_ptr<osg::Group> robotGroup_;
  std::vector<RobotView3DRobot> robots_;
  PartLook look_ = PartLook::Boxes;
  QStringList problems_;
  arena::Arena arena_;
  bool follow_ = true;
  bool hasFollowPoint_ = false;
  double followX_ = 0.0, followY_ = 0.0;
  long long frames_ = 0;
  double paintSeconds_ = 0.0;
};

}  // namespace recolab::widgets

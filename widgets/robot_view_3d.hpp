// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The 3D view: OpenSceneGraph rendering into a QOpenGLWidget (embedded viewer, one frame per
/// paintGL). Shows an arena and any number of robots, each posed by recorded LinkPose frames, with
/// trajectory trails. Orbit/pan/zoom with the mouse (osgGA::TrackballManipulator: left drag orbits, middle
/// or shift+left pans, right drag or the wheel zooms; space re-centres).

#include <QColor>
#include <QOpenGLWidget>
#include <osg/ref_ptr>
#include <vector>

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
  /// Links of robot `index` (the size a frame of LinkPoses must have).
  int linkCount(int index) const;
  /// Poses robot `index` by one recorded frame; false (and nothing changes) if the size does not match.
  bool setLinkPoses(int index, const std::vector<sim::LinkPose>& frame);
  /// The trajectory trail of robot `index` (world points, m), drawn in its colour up to `count` points.
  void setTrail(int index, const std::vector<sim::CorePose>& points, int count);
  void setTrailCount(int index, int count);
  /// Points the camera at the whole arena from above and behind (also the home of the space key).
  void homeCamera();
  /// Points the camera at (x, y) on the floor (m), from a distance that shows a circle of `radius` m.
  void focusOn(double x, double y, double radius);
  /// Frames rendered so far (for tests and frame-rate measurement).
  long long framesRendered() const { return frames_; }
  /// Wall-clock seconds spent inside paintGL (OSG cull + draw submission) over all frames so far.
  double paintSeconds() const { return paintSeconds_; }

 protected:
  void initializeGL() override;
  void resizeGL(int width, int height) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  int osgButton(Qt::MouseButton button, Qt::KeyboardModifiers modifiers) const;

  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> arenaGroup_;
  osg::ref_ptr<osg::Group> robotGroup_;
  std::vector<RobotView3DRobot> robots_;
  arena::Arena arena_;
  long long frames_ = 0;
  double paintSeconds_ = 0.0;
};

}  // namespace recolab::widgets

// SPDX-License-Identifier: GPL-3.0-or-later
#include "robot_view_3d.hpp"

#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLFramebufferObject>
#include <QThreadPool>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osgGA/TrackballManipulator>
#include <osgViewer/Viewer>

#include "osg_scene.hpp"
#include "recolab/export/cad.hpp"

namespace recolab::widgets {

struct RobotView3DRobot {
  robot::Robot robot;  // to draw it again in another PartLook
  osg::Vec4 colour;
  osgscene::RobotNode nodes;
  /// The nodes of the other PartLook, kept for the next switch (none yet: no root).
  osgscene::RobotNode other;
  osg::ref_ptr<osg::Geometry> trail;
  osg::ref_ptr<osg::Geode> trailGeode;
};

namespace {
constexpr double kFieldOfViewDeg = 40.0;                    ///< vertical, degrees
constexpr double kNearPlane = 0.01, kFarPlane = 100.0;      ///< m
constexpr double kHomeDistanceFactor = 1.1;                 ///< camera distance in arena diagonals
constexpr double kHomeElevation = 0.9;                      ///< camera height over its horizontal distance
constexpr int kOsgLeft = 1, kOsgMiddle = 2, kOsgRight = 3;  ///< osgGA button numbers
constexpr double kFrameRadiusFactor = 2.0;  ///< frameRobot: the view shows a circle this many bounding radii
constexpr double kMinFrameRadius = 0.12;    ///< m: a tiny robot is still shown with some floor around it
constexpr double kWheelZoomPerNotch =
    0.85;  ///< distance factor of one wheel notch forward (120 eighths of °)
constexpr double kMinDistance = 0.05, kMaxDistance = 40.0;  ///< m, camera distance limits of zooming
constexpr int kRenderSamples = 4;                           ///< multisampling of renderImage()

// RoboGen's design files are read into the shared cache once per process, on a worker, as soon as a view
// shows a robot: the Printed parts switch then only places cached meshes on the GUI thread (a switch that
// comes first waits only for the files it needs, which the worker is reading).
void preloadDesignsOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    QThreadPool::globalInstance()->start([] { exporter::preloadDesigns(osgscene::designCache()); });
  });
}

osg::Vec4 toOsg(const QColor& c) {
  return {static_cast<float>(c.redF()), static_cast<float>(c.greenF()), static_cast<float>(c.blueF()), 1.0f};
}
}  // namespace

RobotView3D::RobotView3D(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);
  root_ = new osg::Group;
  arenaGroup_ = new osg::Group;
  robotGroup_ = new osg::Group;
  root_->addChild(arenaGroup_);
  root_->addChild(robotGroup_);

  viewer_ = new osgViewer::Viewer;
  // Qt owns the GL context; OSG renders into whatever is current in paintGL.
  window_ = viewer_->setUpViewerAsEmbeddedInWindow(0, 0, std::max(1, width()), std::max(1, height()));
  viewer_->setThreadingModel(osgViewer::Viewer::SingleThreaded);
  viewer_->setSceneData(root_);
  osg::Camera* camera = viewer_->getCamera();
  camera->setClearColor(osgscene::kBackgroundColour);
  camera->setProjectionMatrixAsPerspective(kFieldOfViewDeg, 4.0 / 3.0, kNearPlane, kFarPlane);
  camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
  auto* manipulator = new osgGA::TrackballManipulator;
  manipulator->setAllowThrow(false);  // no spinning after release: frames are drawn on demand only
  viewer_->setCameraManipulator(manipulator);
  // Keep Escape from closing the (embedded) viewer.
  viewer_->setKeyEventSetsDone(0);
  setArena(arena_);
}

RobotView3D::~RobotView3D() {
  // A view never shown has no GL context and no GL objects: its OSG window is closed without making a
  // context current (OSG would complain on stderr that it has none).
  if (!context()) window_->close(false);
  // Release OSG's GL objects while the widget's context still exists.
  makeCurrent();
  robots_.clear();
  viewer_ = nullptr;
  window_ = nullptr;
  doneCurrent();
}

void RobotView3D::setArena(const arena::Arena& arena) {
  arena_ = arena;
  arenaGroup_->removeChildren(0, arenaGroup_->getNumChildren());
  arenaGroup_->addChild(osgscene::makeArena(arena));
  homeCamera();
  update();
}

int RobotView3D::addRobot(const robot::Robot& robot, const QColor& colour) {
  RobotView3DRobot r;
  r.robot = robot;
  r.colour = toOsg(colour);
  preloadDesignsOnce();
  r.nodes = osgscene::makeRobot(robot, r.colour, arena_.start(), look_);
  r.trail = osgscene::makeTrail(toOsg(colour));
  r.trailGeode = new osg::Geode;
  r.trailGeode->addDrawable(r.trail);
  robotGroup_->addChild(r.nodes.root);
  robotGroup_->addChild(r.trailGeode);
  robots_.push_back(std::move(r));
  updateProblems();
  update();
  return static_cast<int>(robots_.size()) - 1;
}

void RobotView3D::clearRobots() {
  robotGroup_->removeChildren(0, robotGroup_->getNumChildren());
  robots_.clear();
  hasFollowPoint_ = false;
  updateProblems();
  update();
}

void RobotView3D::setPartLook(PartLook look) {
  if (look == look_) return;
  look_ = look;
  for (auto& r : robots_) {
    // Each robot keeps the nodes of both looks, so switching back is only a swap; printed parts drawn as
    // boxes for a problem are made again (the design file may be readable now).
    osgscene::RobotNode nodes = r.other.root && r.other.problems.empty()
                                    ? std::move(r.other)
                                    : osgscene::makeRobot(r.robot, r.colour, arena_.start(), look_);
    for (std::size_t i = 0; i < nodes.links.size() && i < r.nodes.links.size(); ++i)
      nodes.links[i]->setMatrix(r.nodes.links[i]->getMatrix());  // keep the pose shown
    robotGroup_->replaceChild(r.nodes.root, nodes.root);
    r.other = std::move(r.nodes);
    r.nodes = std::move(nodes);
  }
  updateProblems();
  update();
}

QStringList RobotView3D::partLookProblems() const {
  return problems_;
}

void RobotView3D::updateProblems() {
  // One line per reason (the same unreadable file usually stops several parts), parts in drawing order.
  std::vector<std::pair<std::string, QStringList>> byReason;
  for (const auto& r : robots_)
    for (const auto& p : r.nodes.problems) {
      auto it =
          std::find_if(byReason.begin(), byReason.end(), [&](const auto& e) { return e.first == p.reason; });
      if (it == byReason.end()) it = byReason.insert(byReason.end(), {p.reason, {}});
      const QString part =
          QStringLiteral("%1 (%2)").arg(QString::fromStdString(p.partId), QString::fromStdString(p.partType));
      if (!it->second.contains(part)) it->second << part;
    }
  QStringList problems;
  for (const auto& [reason, parts] : byReason)
    problems << tr("Printed parts: %1 drawn as boxes: %2")
                    .arg(parts.join(QStringLiteral(", ")), QString::fromStdString(reason));
  if (problems == problems_) return;
  problems_ = problems;
  emit partLookProblemsChanged(problems_);
}

long long RobotView3D::pieceTriangles(int index) const {
  if (index < 0 || index >= robotCount()) return 0;
  return robots_[static_cast<std::size_t>(index)].nodes.pieceTriangles;
}

int RobotView3D::robotCount() const {
  return static_cast<int>(robots_.size());
}

int RobotView3D::linkCount(int index) const {
  if (index < 0 || index >= robotCount()) return 0;
  return static_cast<int>(robots_[static_cast<std::size_t>(index)].nodes.links.size());
}

bool RobotView3D::setLinkPoses(int index, const std::vector<sim::LinkPose>& frame) {
  if (index < 0 || index >= robotCount()) return false;
  auto& links = robots_[static_cast<std::size_t>(index)].nodes.links;
  if (frame.size() != links.size()) return false;
  for (std::size_t i = 0; i < frame.size(); ++i) links[i]->setMatrix(osgscene::linkMatrix(frame[i]));
  update();
  return true;
}

void RobotView3D::setTrail(int index, const std::vector<sim::CorePose>& points, int count) {
  if (index < 0 || index >= robotCount()) return;
  std::vector<osg::Vec3> vertices;
  vertices.reserve(points.size());
  for (const auto& p : points) vertices.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), 0.0f);
  osgscene::setTrail(*robots_[static_cast<std::size_t>(index)].trail, vertices, count);
  update();
}

void RobotView3D::setTrailCount(int index, int count) {
  if (index < 0 || index >= robotCount()) return;
  osgscene::setTrailCount(*robots_[static_cast<std::size_t>(index)].trail, count);
  update();
}

void RobotView3D::homeCamera() {
  focusOn(0.0, 0.0, std::hypot(arena_.sizeX, arena_.sizeY) / 2.0);
}

void RobotView3D::focusOn(double x, double y, double radius) {
  auto* manipulator = static_cast<osgGA::TrackballManipulator*>(viewer_->getCameraManipulator());
  const double distance = 2.0 * kHomeDistanceFactor * radius;
  const osg::Vec3d centre(x, y, 0.0);
  const osg::Vec3d eye = centre + osg::Vec3d(0.0, -distance, kHomeElevation * distance);
  manipulator->setHomePosition(eye, centre, osg::Vec3d(0, 0, 1));
  manipulator->home(0.0);
  update();
}

bool RobotView3D::frameRobot(int index) {
  if (index < 0 || index >= robotCount()) return false;
  auto& root = *robots_[static_cast<std::size_t>(index)].nodes.root;
  root.dirtyBound();  // the link transforms moved since the bound was last computed
  const osg::BoundingSphere bound = root.getBound();
  if (!bound.valid()) return false;
  focusOn(bound.center().x(), bound.center().y(),
          std::max(kMinFrameRadius, kFrameRadiusFactor * static_cast<double>(bound.radius())));
  return true;
}

void RobotView3D::setFollow(bool on) {
  follow_ = on;
}

void RobotView3D::setFollowPoint(double x, double y) {
  if (follow_ && hasFollowPoint_ && (x != followX_ || y != followY_)) {
    auto* manipulator = static_cast<osgGA::TrackballManipulator*>(viewer_->getCameraManipulator());
    manipulator->setCenter(manipulator->getCenter() + osg::Vec3d(x - followX_, y - followY_, 0.0));
    update();
  }
  followX_ = x;
  followY_ = y;
  hasFollowPoint_ = true;
}

double RobotView3D::cameraDistance() const {
  return static_cast<const osgGA::TrackballManipulator*>(viewer_->getCameraManipulator())->getDistance();
}

QPointF RobotView3D::project(double x, double y, double z) const {
  const osg::Camera* camera = viewer_->getCamera();
  const osg::Matrixd m = viewer_->getCameraManipulator()->getInverseMatrix() * camera->getProjectionMatrix() *
                         camera->getViewport()->computeWindowMatrix();
  const osg::Vec3d p = osg::Vec3d(x, y, z) * m;
  const qreal r = devicePixelRatioF();
  return {p.x() / r, (camera->getViewport()->height() - p.y()) / r};
}

bool RobotView3D::floorPointAt(const QPointF& position, double* x, double* y) const {
  const osg::Camera* camera = viewer_->getCamera();
  const osg::Matrixd m = viewer_->getCameraManipulator()->getInverseMatrix() * camera->getProjectionMatrix() *
                         camera->getViewport()->computeWindowMatrix();
  const osg::Matrixd inverse = osg::Matrixd::inverse(m);
  const qreal r = devicePixelRatioF();
  const double wx = position.x() * r, wy = camera->getViewport()->height() - position.y() * r;
  const osg::Vec3d nearPoint = osg::Vec3d(wx, wy, 0.0) * inverse,
                   farPoint = osg::Vec3d(wx, wy, 1.0) * inverse;
  const double dz = farPoint.z() - nearPoint.z();
  if (dz >= 0.0) return false;  // looking up or along the floor
  const double t = -nearPoint.z() / dz;
  if (t < 0.0 || t > 1.0) return false;  // behind the camera or beyond the far plane
  *x = nearPoint.x() + t * (farPoint.x() - nearPoint.x());
  *y = nearPoint.y() + t * (farPoint.y() - nearPoint.y());
  return true;
}

void RobotView3D::zoomAt(const QPointF& position, double factor) {
  auto* manipulator = static_cast<osgGA::TrackballManipulator*>(viewer_->getCameraManipulator());
  const double distance = manipulator->getDistance();
  const double target = std::clamp(distance * factor, kMinDistance, kMaxDistance);
  if (!(distance > 0.0) || target == distance) return;
  const double s = target / distance;
  // Scaling the camera about a point P keeps P's direction from the eye, so P stays under the cursor:
  // the orbit centre moves towards P by the same factor as the distance shrinks.
  const osg::Vec3d centre = manipulator->getCenter();
  osg::Vec3d anchor = centre;
  double x = 0.0, y = 0.0;
  if (floorPointAt(position, &x, &y)) anchor = osg::Vec3d(x, y, 0.0);
  manipulator->setCenter(anchor + (centre - anchor) * s);
  manipulator->setDistance(target);
  update();
}

QImage RobotView3D::renderImage(const QSize& size) {
  if (!context() || size.isEmpty()) return {};
  makeCurrent();
  QOpenGLFramebufferObjectFormat format;
  format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
  format.setSamples(kRenderSamples);
  QImage image;
  {
    QOpenGLFramebufferObject fbo(size, format);
    if (fbo.isValid() && fbo.bind()) {
      osg::Camera* camera = viewer_->getCamera();
      camera->setViewport(0, 0, size.width(), size.height());
      setProjection(size.width(), size.height());
      viewer_->frame();
      image = fbo.toImage();
      fbo.release();
    }
  }
  const qreal ratio = devicePixelRatioF();
  const int pw = std::max(1, static_cast<int>(width() * ratio)),
            ph = std::max(1, static_cast<int>(height() * ratio));
  viewer_->getCamera()->setViewport(0, 0, pw, ph);
  setProjection(pw, ph);
  doneCurrent();
  update();
  return image;
}

void RobotView3D::setProjection(int w, int h) {
  viewer_->getCamera()->setProjectionMatrixAsPerspective(
      kFieldOfViewDeg, static_cast<double>(w) / std::max(1, h), kNearPlane, kFarPlane);
}

void RobotView3D::initializeGL() {}

void RobotView3D::resizeGL(int w, int h) {
  const qreal ratio = devicePixelRatioF();
  const int pw = std::max(1, static_cast<int>(w * ratio)), ph = std::max(1, static_cast<int>(h * ratio));
  window_->resized(0, 0, pw, ph);
  window_->getEventQueue()->windowResize(0, 0, pw, ph);
  viewer_->getCamera()->setViewport(0, 0, pw, ph);
  setProjection(pw, ph);
}

void RobotView3D::paintGL() {
  QElapsedTimer clock;
  clock.start();
  viewer_->frame();
  ++frames_;
  paintSeconds_ += static_cast<double>(clock.nsecsElapsed()) * 1e-9;
}

int RobotView3D::osgButton(Qt::MouseButton button, Qt::KeyboardModifiers modifiers) const {
  switch (button) {
    case Qt::LeftButton:
      return (modifiers & Qt::ShiftModifier) ? kOsgMiddle : kOsgLeft;
    case Qt::MiddleButton:
      return kOsgMiddle;
    case Qt::RightButton:
      return kOsgRight;
    default:
      return 0;
  }
}

void RobotView3D::mousePressEvent(QMouseEvent* e) {
  const qreal r = devicePixelRatioF();
  window_->getEventQueue()->mouseButtonPress(static_cast<float>(e->position().x() * r),
                                             static_cast<float>(e->position().y() * r),
                                             static_cast<unsigned>(osgButton(e->button(), e->modifiers())));
  update();
}

void RobotView3D::mouseReleaseEvent(QMouseEvent* e) {
  const qreal r = devicePixelRatioF();
  window_->getEventQueue()->mouseButtonRelease(static_cast<float>(e->position().x() * r),
                                               static_cast<float>(e->position().y() * r),
                                               static_cast<unsigned>(osgButton(e->button(), e->modifiers())));
  update();
}

void RobotView3D::mouseMoveEvent(QMouseEvent* e) {
  const qreal r = devicePixelRatioF();
  window_->getEventQueue()->mouseMotion(static_cast<float>(e->position().x() * r),
                                        static_cast<float>(e->position().y() * r));
  update();
}

void RobotView3D::mouseDoubleClickEvent(QMouseEvent* e) {
  const qreal r = devicePixelRatioF();
  window_->getEventQueue()->mouseDoubleButtonPress(
      static_cast<float>(e->position().x() * r), static_cast<float>(e->position().y() * r),
      static_cast<unsigned>(osgButton(e->button(), e->modifiers())));
  update();
}

void RobotView3D::wheelEvent(QWheelEvent* e) {
  // Wheel forward (away from the user) zooms in, as in map and CAD programs; high-resolution wheels and
  // touchpads send fractions of a notch.
  const double notches = e->angleDelta().y() / 120.0;
  if (notches != 0.0) zoomAt(e->position(), std::pow(kWheelZoomPerNotch, notches));
  e->accept();
}

}  // namespace recolab::widgets

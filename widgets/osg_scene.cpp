// SPDX-License-Identifier: GPL-3.0-or-later
#include "osg_scene.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <osg/Geode>
#include <osg/LineWidth>
#include <osg/Shape>
#include <osg/ShapeDrawable>

#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"
#include "recolab/export/cad.hpp"

namespace recolab::widgets::osgscene {

namespace {
constexpr float kFloorThickness = 0.01f;     ///< m, below z = 0
constexpr float kGoalDiscHeight = 0.002f;    ///< m, drawn just above the floor
constexpr float kLightMarkerRadius = 0.02f;  ///< m
constexpr float kTrailWidth = 2.5f;          ///< px
constexpr float kTrailLift = 0.003f;         ///< m above the floor so the trail is not z-fighting it
constexpr float kGridSpacing = 0.25f;        ///< m between floor grid lines
constexpr float kGridLift = 0.001f;          ///< m above the floor

osg::Quat yawQuat(double yaw) {
  return osg::Quat(yaw, osg::Vec3(0, 0, 1));
}

osg::ref_ptr<osg::ShapeDrawable> boxDrawable(const osg::Vec3& centre, const osg::Vec3& size,
                                             const osg::Quat& rotation, const osg::Vec4& colour) {
  auto box = makeRef<osg::Box>(centre, size.x(), size.y(), size.z());
  box->setRotation(rotation);
  auto drawable = makeRef<osg::ShapeDrawable>(box.get());
  drawable->setColor(colour);
  return drawable;
}
// Lines every kGridSpacing across the floor, through its centre: with the camera following a robot, they
// show it moving (and how far).
osg::ref_ptr<osg::Geometry> makeGrid(float sx, float sy) {
  auto vertices = makeRef<osg::Vec3Array>();
  const int nx = static_cast<int>(std::floor(sx / 2 / kGridSpacing)),
            ny = static_cast<int>(std::floor(sy / 2 / kGridSpacing));
  for (int i = -nx; i <= nx; ++i) {
    vertices->push_back({i * kGridSpacing, -sy / 2, kGridLift});
    vertices->push_back({i * kGridSpacing, sy / 2, kGridLift});
  }
  for (int j = -ny; j <= ny; ++j) {
    vertices->push_back({-sx / 2, j * kGridSpacing, kGridLift});
    vertices->push_back({sx / 2, j * kGridSpacing, kGridLift});
  }
  auto grid = makeRef<osg::Geometry>();
  grid->setVertexArray(vertices.get());
  auto colours = makeRef<osg::Vec4Array>();
  colours->push_back(kGridColour);
  grid->setColorArray(colours.get(), osg::Array::BIND_OVERALL);
  grid->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, static_cast<GLsizei>(vertices->size())));
  grid->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  return grid;
}

}  // namespace

osg::ref_ptr<osg::Node> makeArena(const arena::Arena& a) {
  auto geode = makeRef<osg::Geode>();
  const auto sx = static_cast<float>(a.sizeX), sy = static_cast<float>(a.sizeY);
  geode->addDrawable(boxDrawable({0, 0, -kFloorThickness / 2}, {sx, sy, kFloorThickness}, {}, kFloorColour));
  geode->addDrawable(makeGrid(sx, sy));
  if (a.wallHeight > 0.0) {
    const auto h = static_cast<float>(a.wallHeight), t = static_cast<float>(a.wallThickness);
    // Walls stand just outside the arena's size, corners closed.
    geode->addDrawable(boxDrawable({0, sy / 2 + t / 2, h / 2}, {sx + 2 * t, t, h}, {}, kWallColour));
    geode->addDrawable(boxDrawable({0, -sy / 2 - t / 2, h / 2}, {sx + 2 * t, t, h}, {}, kWallColour));
    geode->addDrawable(boxDrawable({sx / 2 + t / 2, 0, h / 2}, {t, sy, h}, {}, kWallColour));
    geode->addDrawable(boxDrawable({-sx / 2 - t / 2, 0, h / 2}, {t, sy, h}, {}, kWallColour));
  }
  for (const auto& o : a.obstacles)
    geode->addDrawable(
        boxDrawable({static_cast<float>(o.x), static_cast<float>(o.y), static_cast<float>(o.sizeZ / 2)},
                    {static_cast<float>(o.sizeX), static_cast<float>(o.sizeY), static_cast<float>(o.sizeZ)},
                    yawQuat(o.yaw), kObstacleColour));
  for (const auto& g : a.goals) {
    auto disc = makeRef<osg::Cylinder>(
        osg::Vec3(static_cast<float>(g.x), static_cast<float>(g.y), kGoalDiscHeight / 2),
        static_cast<float>(g.radius), kGoalDiscHeight);
    auto drawable = makeRef<osg::ShapeDrawable>(disc.get());
    drawable->setColor(kGoalColour);
    geode->addDrawable(drawable);
  }
  for (const auto& l : a.lights) {
    auto sphere = makeRef<osg::Sphere>(
        osg::Vec3(static_cast<float>(l.x), static_cast<float>(l.y), static_cast<float>(l.z)),
        kLightMarkerRadius);
    auto drawable = makeRef<osg::ShapeDrawable>(sphere.get());
    drawable->setColor(kLightColour);
    geode->addDrawable(drawable);
  }
  return geode;
}

namespace {

void addBoxes(osg::Geode& geode, const std::vector<body::Box>& boxes, const osg::Vec4& colour) {
  for (const auto& box : boxes) {
    if (box.cylinder) {  // wheels and hubs: along the box's x (osg's cylinders lie along z)
      const Eigen::Quaterniond q(box.axes *
                                 Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
      auto cylinder = makeRef<osg::Cylinder>(
          osg::Vec3(static_cast<float>(box.center.x()), static_cast<float>(box.center.y()),
                    static_cast<float>(box.center.z())),
          static_cast<float>(box.halfExtents.y()), static_cast<float>(2.0 * box.halfExtents.x()));
      cylinder->setRotation(osg::Quat(q.x(), q.y(), q.z(), q.w()));
      auto drawable = makeRef<osg::ShapeDrawable>(cylinder.get());
      drawable->setColor(colour);
      geode.addDrawable(drawable);
      continue;
    }
    const Eigen::Quaterniond q(box.axes);
    const Eigen::Vector3d size = 2.0 * box.halfExtents;
    geode.addDrawable(boxDrawable(
        osg::Vec3(static_cast<float>(box.center.x()), static_cast<float>(box.center.y()),
                  static_cast<float>(box.center.z())),
        osg::Vec3(static_cast<float>(size.x()), static_cast<float>(size.y()), static_cast<float>(size.z())),
        osg::Quat(q.x(), q.y(), q.z(), q.w()), colour));
  }
}

// A printed piece's mesh (mm, print frame) on its part frame (m), flat shaded: each triangle has its own
// three vertices and normal.
osg::ref_ptr<osg::Geometry> pieceDrawable(const exporter::PrintedPiece& piece, const osg::Vec4& colour) {
  auto vertices = makeRef<osg::Vec3Array>();
  auto normals = makeRef<osg::Vec3Array>();
  vertices->reserve(3 * piece.mesh.triangles.size());
  normals->reserve(3 * piece.mesh.triangles.size());
  const double metres = 1.0 / exporter::kMillimetresPerMetre;
  for (const auto& t : piece.mesh.triangles) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k)
      p[k] = piece.partFromPrint * piece.mesh.vertices[static_cast<std::size_t>(t[k])];
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
    for (const auto& v : p) {
      vertices->push_back(osg::Vec3(static_cast<float>(v.x() * metres), static_cast<float>(v.y() * metres),
                                    static_cast<float>(v.z() * metres)));
      normals->push_back(
          osg::Vec3(static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())));
    }
  }
  auto geometry = makeRef<osg::Geometry>();
  geometry->setVertexArray(vertices.get());
  geometry->setNormalArray(normals.get(), osg::Array::BIND_PER_VERTEX);
  auto colours = makeRef<osg::Vec4Array>();
  colours->push_back(colour);
  geometry->setColorArray(colours.get(), osg::Array::BIND_OVERALL);
  geometry->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices->size())));
  return geometry;
}

// The printed pieces of a part, or none (drawn as boxes) if it has none or they cannot be made; then
// `problem` says why.
std::vector<exporter::PrintedPiece> piecesToDraw(const body::BodyNode& node, std::string* problem) {
  exporter::CadOptions cad;
  cad.openScadBars = false;  // a view runs no program: a parametric bar is ReCoLab's generated bar
  cad.designCache = &designCache();
  try {
    return exporter::printedPieces(node, cad);
  } catch (const Error& e) {
    *problem = e.what();  // a design file that cannot be read: the boxes still show the simulated part
    return {};
  }
}

}  // namespace

exporter::DesignMeshCache& designCache() {
  // Never destroyed: a worker may still be filling it while the program exits.
  static auto* cache = new exporter::DesignMeshCache;
  return *cache;
}

RobotNode makeRobot(const robot::Robot& robot, const osg::Vec4& colour, const arena::Pose2& start,
                    PartLook look) {
  RobotNode out;
  out.root = makeRef<osg::Group>();
  const body::Assembly assembly = body::assemble(robot.body);
  // Rest pose: the robot frame yawed to the start and lifted so its lowest box touches the floor.
  const Eigen::Isometry3d place = Eigen::Translation3d(start.x, start.y, -assembly.minZ()) *
                                  Eigen::AngleAxisd(start.yaw, Eigen::Vector3d::UnitZ());
  for (const auto& part : assembly.parts) {
    const osg::Vec4 partColour = part.node && body::isCore(part.node->type) ? kCoreColour : colour;
    std::vector<exporter::PrintedPiece> pieces;
    if (look == PartLook::PrintedParts && part.node) {
      std::string problem;
      pieces = piecesToDraw(*part.node, &problem);
      if (!problem.empty())
        out.problems.push_back({part.node->id, std::string(body::partSpec(part.node->type).name), problem});
    }
    for (std::size_t li = 0; li < part.geometry.links.size(); ++li) {
      const auto& link = part.geometry.links[li];
      auto geode = makeRef<osg::Geode>();
      if (pieces.empty()) {
        addBoxes(*geode, link.boxes, partColour);
      } else {
        for (const auto& piece : pieces)
          if (piece.link == static_cast<int>(li)) {
            geode->addDrawable(pieceDrawable(piece, partColour));
            out.pieceTriangles += static_cast<long long>(piece.mesh.triangles.size());
          }
        std::vector<body::Box> servos;
        for (const auto& box : link.boxes)
          if (exporter::isServo(box)) servos.push_back(box);
        addBoxes(*geode, servos, kServoColour);
      }
      auto transform = makeRef<osg::MatrixTransform>();
      transform->addChild(geode);
      // A link's frame coincides with its part's frame at joint angle zero.
      const Eigen::Isometry3d pose = place * part.pose;
      const Eigen::Quaterniond q(pose.rotation());
      const osg::Matrix m =
          osg::Matrix::rotate(osg::Quat(q.x(), q.y(), q.z(), q.w())) *
          osg::Matrix::translate(pose.translation().x(), pose.translation().y(), pose.translation().z());
      transform->setMatrix(m);
      out.root->addChild(transform);
      out.links.push_back(transform);
      out.rest.push_back(m);
    }
  }
  return out;
}

osg::Matrix linkMatrix(const sim::LinkPose& p) {
  return osg::Matrix::rotate(osg::Quat(p.qx, p.qy, p.qz, p.qw)) * osg::Matrix::translate(p.px, p.py, p.pz);
}

osg::ref_ptr<osg::Geometry> makeTrail(const osg::Vec4& colour) {
  auto geometry = makeRef<osg::Geometry>();
  geometry->setUseDisplayList(false);
  geometry->setUseVertexBufferObjects(true);
  geometry->setDataVariance(osg::Object::DYNAMIC);
  geometry->setVertexArray(new osg::Vec3Array);
  auto colours = makeRef<osg::Vec4Array>();
  colours->push_back(colour);
  geometry->setColorArray(colours.get(), osg::Array::BIND_OVERALL);
  geometry->addPrimitiveSet(new osg::DrawArrays(GL_LINE_STRIP, 0, 0));
  osg::StateSet* state = geometry->getOrCreateStateSet();
  state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  state->setAttribute(new osg::LineWidth(kTrailWidth));
  return geometry;
}

void setTrail(osg::Geometry& trail, const std::vector<osg::Vec3>& points, int count) {
  auto* vertices = static_cast<osg::Vec3Array*>(trail.getVertexArray());
  vertices->clear();
  for (const auto& p : points) vertices->push_back(osg::Vec3(p.x(), p.y(), p.z() + kTrailLift));
  vertices->dirty();
  trail.dirtyBound();
  setTrailCount(trail, count);
}

void setTrailCount(osg::Geometry& trail, int count) {
  auto* vertices = static_cast<osg::Vec3Array*>(trail.getVertexArray());
  auto* draw = static_cast<osg::DrawArrays*>(trail.getPrimitiveSet(0));
  draw->setCount(std::clamp(count, 0, static_cast<int>(vertices->size())));
  draw->dirty();
}

}  // namespace recolab::widgets::osgscene

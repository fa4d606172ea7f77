// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file OpenSceneGraph nodes for the 3D view: the arena (floor, walls, obstacles, goal discs, lights) and
/// a robot (one transform per link, holding that link's boxes from body::assemble), plus trajectory trails.
/// Widget-side code only: the core never sees OSG.

#include <osg/Geometry>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>
#include <string>
#include <utility>
#include <vector>

#include "part_look.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::exporter {
class DesignMeshCache;
}

namespace recolab::widgets::osgscene {

/// osg::ref_ptr to a new T (OSG 3.6 has no make_ref).
template <class T, class... Args>
osg::ref_ptr<T> makeRef(Args&&... args) {
  return osg::ref_ptr<T>(new T(std::forward<Args>(args)...));
}

/// Colours of the scene (RGBA in [0,1]); tests look for them in rendered frames.
inline const osg::Vec4 kFloorColour{0.78f, 0.78f, 0.74f, 1.0f};
inline const osg::Vec4 kGridColour{0.56f, 0.56f, 0.53f, 1.0f};  ///< floor grid lines (unlit)
inline const osg::Vec4 kWallColour{0.45f, 0.36f, 0.28f, 1.0f};
inline const osg::Vec4 kObstacleColour{0.55f, 0.30f, 0.55f, 1.0f};
inline const osg::Vec4 kGoalColour{0.10f, 0.80f, 0.20f, 1.0f};
inline const osg::Vec4 kLightColour{1.0f, 0.95f, 0.3f, 1.0f};
inline const osg::Vec4 kCoreColour{0.15f, 0.15f, 0.15f, 1.0f};
inline const osg::Vec4 kBackgroundColour{0.62f, 0.76f, 0.90f, 1.0f};

/// The arena as a node (z up, floor top at z = 0), with grid lines every 0.25 m on the floor.
osg::ref_ptr<osg::Node> makeArena(const arena::Arena& arena);

/// A part drawn as its boxes in PartLook::PrintedParts although it has printed pieces: they could not be
/// made (a design file that cannot be read).
struct PartProblem {
  std::string partId;
  std::string partType;  ///< the catalogue's name, e.g. "active_hinge"
  std::string reason;    ///< the error, naming the file
};

/// A robot's drawable: `links[i]` is the transform of link i in LinkPose order (parts in pre-order, links
/// within each part); `rest[i]` is its pose with all joints at zero, standing on the floor at `start`.
struct RobotNode {
  osg::ref_ptr<osg::Group> root;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> links;
  std::vector<osg::Matrix> rest;
  long long pieceTriangles = 0;       ///< triangles of printed pieces drawn (PartLook::PrintedParts)
  std::vector<PartProblem> problems;  ///< parts drawn as boxes because their pieces could not be made
};

/// The design meshes the 3D views draw printed parts from: one cache for the process, shared by every
/// view, robot, part and switch, and safe to fill from any thread.
exporter::DesignMeshCache& designCache();
inline const osg::Vec4 kServoColour{0.20f, 0.22f, 0.30f, 1.0f};  ///< bought servos (PrintedParts)

/// The core is drawn dark, every other part in `colour`.
RobotNode makeRobot(const robot::Robot& robot, const osg::Vec4& colour, const arena::Pose2& start,
                    PartLook look = PartLook::Boxes);

/// World matrix of a recorded link pose.
osg::Matrix linkMatrix(const sim::LinkPose& pose);

/// A line strip (unlit) whose vertices are set later with setTrail.
osg::ref_ptr<osg::Geometry> makeTrail(const osg::Vec4& colour);
/// Sets the trail's points and draws the first `count` of them.
void setTrail(osg::Geometry& trail, const std::vector<osg::Vec3>& points, int count);
void setTrailCount(osg::Geometry& trail, int count);

}  // namespace recolab::widgets::osgscene

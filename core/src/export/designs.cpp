// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's print designs placed on ReCoLab's part frames, and OpenSCAD runs (parametric bars, unions).
//
// Facts from lis-epfl/robogen 8b710b9 (read, not copied): src/utils/RobogenUtils.cpp maps each body of a
// part to a visualiser model (models/*.stl), an offset from the body's centre (fromOde: m to mm) and an
// attitude; src/render/Mesh.cpp first centres every model on its bounding box. The bodies are the boxes of
// src/model/components/*Model.cpp: the core's box (centre), the hinges' slot plates (centres at x = 0.75 mm
// and at the tail plate). Bounding-box centres below are the visualiser models' (mm).
//
// The rotational parts (ALLOW_ROTATIONAL_COMPONENTS) have no print file; their visualiser models are used
// (models/*.stl). A wheel's or wheg's body is a cylinder, which src/model/Model.cpp:201-209 (addCylinder,
// direction 1) turns 90 degrees about y: the body's z is the part's x. Their render models
// (src/render/components/*RenderModel.cpp) rescale the centred model by (s, s, 1), s = radius / a base
// radius. Only the wheels and the wheg are here, as their turning links' pieces. Not usable as printed
// files: ActiveRotation_Motor_Holder.stl (a holder and a servo block, two overlapping shells, 14 normals
// admesh fixes) and PassiveRotation_Frame.stl (two shells for admesh), so the parent-side plate stays
// ReCoLab's generated piece (cad.cpp); ActiveRotation_Connection.stl (the rotator's turning plate) has a
// zero-area triangle closing a T-junction (file triangle 3486), which the exporter's closed-manifold check
// rejects, so the rotator has no design here: both its pieces are generated (cad.cpp rotatorPieces).

#include "recolab/export/designs.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "recolab/body/geometry.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/export/process.hpp"

namespace recolab::exporter {

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d rows(double a, double b, double c, double d, double e, double f, double g, double h, double i) {
  Matrix3d m;
  m << a, b, c, d, e, f, g, h, i;
  return m;
}

// Exact quarter-turn attitudes (osg::Quat(angle, axis) applied to a column vector).
const Matrix3d kIdentity = Matrix3d::Identity();
const Matrix3d kRx90 = rows(1, 0, 0, 0, 0, -1, 0, 1, 0);
const Matrix3d kRx180 = rows(1, 0, 0, 0, -1, 0, 0, 0, -1);
const Matrix3d kRx270 = rows(1, 0, 0, 0, 0, 1, 0, -1, 0);
const Matrix3d kRy90 = rows(0, 0, 1, 0, 1, 0, -1, 0, 0);
const Matrix3d kRy180 = rows(-1, 0, 0, 0, 1, 0, 0, 0, -1);
const Matrix3d kRz270 = rows(0, 1, 0, -1, 0, 0, 0, 0, 1);  // −90° about z

// Print orientations, part frame to print frame: the parent-side connection face (−x) on the bed, the
// child-side one (+x, the second piece of a hinge) on the bed, or the part's bottom (−z, core and bricks).
const Matrix3d kParentFaceDown = rows(0, 0, -1, 0, 1, 0, 1, 0, 0);
const Matrix3d kChildFaceDown = rows(0, 0, 1, 0, 1, 0, -1, 0, 0);
const Matrix3d kBottomDown = kIdentity;

constexpr double kT = 1.5;  // slot plate thickness, mm

// RoboGen's visualiser placement: p_part = body + offset + R (p_model − centre).
Isometry3d visualiser(const Vector3d& body, const Vector3d& offset, const Matrix3d& r,
                      const Vector3d& centre) {
  Isometry3d t = Isometry3d::Identity();
  t.linear() = r;
  t.translation() = body + offset - r * centre;
  return t;
}

// The same on a cylinder body (its z along the part's x, Model.cpp:201-203) with RoboGen's rescale of the
// centred model (Mesh.cpp rescaleMesh): p_part = body + Ry90 (offset + R S (p_model − centre)), S =
// diag(scale); the piece's mesh is scaled by S first (DesignPiece::scale), so the translation takes S centre.
Isometry3d onCylinder(const Vector3d& body, const Vector3d& offset, const Matrix3d& r, const Vector3d& centre,
                      const Vector3d& scale) {
  Isometry3d t = Isometry3d::Identity();
  t.linear() = kRy90 * r;
  t.translation() = body + kRy90 * (offset - r * scale.cwiseProduct(centre));
  return t;
}

// Moves `t` along x so that `facePoint` (file coordinates, on the connection plate's outer face) lands at
// x = `faceX` of the part frame.
Isometry3d onFace(Isometry3d t, const Vector3d& facePoint, double faceX) {
  t.translation().x() += faceX - (t * facePoint).x();
  return t;
}

DesignPiece piece(std::string file, std::string name, int link, const Isometry3d& partFromFile,
                  const Matrix3d& printFromPart, const Vector3d& scale = Vector3d::Ones()) {
  DesignPiece d;
  d.file = std::move(file);
  d.piece = std::move(name);
  d.link = link;
  d.scale = scale;
  d.partFromFile = partFromFile;
  d.printFromFile = printFromPart * partFromFile.linear();
  return d;
}

// Runs `openscad -o out in` in `dir`; throws Error with OpenSCAD's log on failure.
void runOpenScad(const std::filesystem::path& openscad, const std::filesystem::path& dir,
                 const std::string& in, const std::string& out) {
  const ToolRun run = runTool(openscad, {"-o", out, in}, dir, "openscad.log");
  if (!run.ok() || !std::filesystem::exists(dir / out)) {
    throw Error(openscad.string() + " failed on " + in + ": " + run.output);
  }
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

std::vector<DesignPiece> robogenDesigns(body::PartType type, std::span<const double> params) {
  using body::PartType;
  namespace dims = body::dims;
  const double brickCentre = 1000.0 * dims::kBrickSlotDepth;  // 19 mm
  // Rotational parts (geometry.cpp): the servo's far end, where the turning piece is screwed on.
  const double servoEnd = kT + 1000.0 * dims::kRotServoLength;  // 38.3 mm
  const double radius = 1000.0 * body::wheelRadius(params);     // mm
  switch (type) {
    case PartType::Core:
    case PartType::CoreNoImu:
    case PartType::FixedBrick: {
      // CoreComponent.stl (the visualiser's core and brick; Core_FDM.stl has its frame): attitude 90° about x
      // ("plate down, Arduino on top"), no offset; bounding-box centre (0, 17.75, 0).
      const Vector3d centre = body::isCore(type) ? Vector3d::Zero() : Vector3d(brickCentre, 0, 0);
      return {piece("Core_FDM.stl", "", 0, visualiser(centre, Vector3d::Zero(), kRx90, {0, 17.75, 0}),
                    kBottomDown)};
    }
    case PartType::ActiveHinge: {
      // Slot A: ActiveHinge_Frame.stl, offset (FRAME_LENGTH / 2, 0, 0) = (10.25, 0, 0) from the root plate's
      // centre (x = 0.75), attitude 180° about x; centre (9.5, 18, 5). Plate face at file x = −1.5.
      const Isometry3d frame =
          onFace(visualiser({kT / 2, 0, 0}, {10.25, 0, 0}, kRx180, {9.5, 18, 5}), {-1.5, 18, 5}, 0.0);
      // Slot B: the visualiser's ActiveCardanHinge_Servo_Holder.stl at offset (−SERVO_LENGTH / 2,
      // −2 SERVO_POSITION_OFFSET, 0) = (−13.75, −1, 0) from the tail plate's centre (x = 37.75), attitude
      // 270° about x, centre (−8.625, 6, 11.375). The print file ActiveHinge_ServoHolder.stl matches it by
      // its faces with model = (y − 23, z − 0.125, x + 16.75); its plate's outer face is at file y = 29.
      Isometry3d fdmToModel = Isometry3d::Identity();
      fdmToModel.linear() = rows(0, 1, 0, 0, 0, 1, 1, 0, 0);
      fdmToModel.translation() = Vector3d(-23.0, -0.125, 16.75);
      const double tail = 37.75;  // the tail plate's centre (geometry.cpp)
      const Isometry3d holder =
          onFace(visualiser({tail, 0, 0}, {-13.75, -1, 0}, kRx270, {-8.625, 6, 11.375}) * fdmToModel,
                 {0, 29, 6}, tail + kT / 2);
      return {piece("ActiveHinge_Frame.stl", "parent", 0, frame, kParentFaceDown),
              piece("ActiveHinge_ServoHolder.stl", "child", 1, holder, kChildFaceDown)};
    }
    case PartType::PassiveHinge: {
      // PassiveHinge.stl for both sides: offsets ±CONNNECTION_PART_LENGTH / 2 = ±10.25 from the plates'
      // centres (x = 0.75 and 39.25), side B turned 180° about y; centre (−33.6919, 16.75, 10). Plate face
      // at file x = −45.0669.
      const Vector3d centre{-33.6919, 16.75, 10};
      const Isometry3d a =
          onFace(visualiser({kT / 2, 0, 0}, {10.25, 0, 0}, kIdentity, centre), {-45.0669, 16.75, 10}, 0.0);
      const Isometry3d b =
          onFace(visualiser({39.25, 0, 0}, {-10.25, 0, 0}, kRy180, centre), {-45.0669, 16.75, 10}, 40.0);
      return {piece("PassiveHinge.stl", "parent", 0, a, kParentFaceDown),
              piece("PassiveHinge.stl", "child", 1, b, kChildFaceDown)};
    }
    case PartType::LightSensor: {
      // LightSensor_External.stl (LightSensor.stl has its frame): offset ((SENSOR_PLATFORM_THICKNESS +
      // SENSOR_CYLINDER_HEIGHT) / 2, 0, 0) = (4, 0, 0) from the base's centre, attitude 90° about y; centre
      // (0, 0, 1.25). Base face at file z = −3.5.
      const Isometry3d t =
          onFace(visualiser({kT / 2, 0, 0}, {4, 0, 0}, kRy90, {0, 0, 1.25}), {0, 0, -3.5}, 0.0);
      return {piece("LightSensor.stl", "", 0, t, kParentFaceDown)};
    }
    case PartType::IrSensor: {
      // IrSensor.stl (the FDM parts A and B share its frame): offset (SENSOR_PLATFORM_THICKNESS / 2, 0, 0) =
      // (2.75, 0, 0), attitude 90° about y; centre (0, 0, 3.5). Base face at file z = 0.
      const Isometry3d t =
          onFace(visualiser({kT / 2, 0, 0}, {2.75, 0, 0}, kRy90, {0, 0, 3.5}), {0, 0, 0}, 0.0);
      return {piece("IrSensor_FDM_PartA.stl", "partA", 0, t, kParentFaceDown),
              piece("IrSensor_FDM_PartB.stl", "partB", 0, t, kParentFaceDown)};
    }
    case PartType::ActiveWheel: {
      // ActiveRotation_Wheel.stl (RobogenUtils.cpp:686-688) on the wheel's cylinder, centre x = servoEnd −
      // WHEEL_ATTACHMENT_THICKNESS − WHEEL_THICKNESS / 2 = 30.8 (ActiveWheelModel.cpp:83-84); offset (0, 0,
      // WHEEL_ATTACHMENT_THICKNESS / 2) = (0, 0, 3) (RobogenUtils.cpp:790-793); attitude Quat(−90°, z) *
      // Quat(180°, x) (RobogenUtils.cpp:905-908), i.e. Rx(180) Rz(−90); rescaled by (r / 40, r / 40, 1)
      // before it is placed (ActiveWheelRenderModel.cpp:74-80, then 104-107). Centre (0, 0, −1.5): the 3 mm
      // wheel (file z 0..3) on the simulated wheel, its 6 mm hub (z −6..0) reaching the servo's end. Printed
      // with the wheel's outer face (the part's −x) on the bed.
      const double s = radius / 40.0;
      const Vector3d scale{s, s, 1};
      const double centre = servoEnd - 1000.0 * (dims::kWheelAttachmentThickness + dims::kWheelThickness / 2);
      const Isometry3d t = onCylinder({centre, 0, 0}, {0, 0, 3}, kRx180 * kRz270, {0, 0, -1.5}, scale);
      return {piece("ActiveRotation_Wheel.stl", "child", 1, t, kParentFaceDown, scale)};
    }
    case PartType::ActiveWheg: {
      // ActiveRotation_Wheg.stl (RobogenUtils.cpp:694-696) on the hub's cylinder, centre x = servoEnd −
      // WHEG_ATTACHMENT_THICKNESS − WHEG_THICKNESS / 2 = 30.3 (ActiveWhegModel.cpp:91-92); offset (11.5, 0,
      // WHEG_ATTACHMENT_THICKNESS / 2) = (11.5, 0, 3) (RobogenUtils.cpp:804-807: the three spokes' bounding
      // box is off the hub); attitude Quat(−90°, z) (RobogenUtils.cpp:915-917). The rescale by (r / 38,
      // r / 38, 1) wraps the placed model (ActiveWhegRenderModel.cpp:97-100, then 104-110), so it scales the
      // offset too; it commutes with the turn about z. Centre (0, 11.7856, 4.5): the spokes (file z 0..4)
      // on the simulated hub and spokes, the hub (z 4..9) towards the servo. Printed spokes down (−x).
      const double s = radius / 38.0;
      const Vector3d scale{s, s, 1};
      const double centre = servoEnd - 1000.0 * (dims::kWheelAttachmentThickness + dims::kWhegThickness / 2);
      const Isometry3d t = onCylinder({centre, 0, 0}, scale.cwiseProduct(Vector3d(11.5, 0, 3)), kRz270,
                                      {0, 11.785635, 4.5}, scale);
      return {piece("ActiveRotation_Wheg.stl", "child", 1, t, kParentFaceDown, scale)};
    }
    case PartType::PassiveWheel: {
      // PassiveRotation_Wheel.stl (RobogenUtils.cpp:702-704) on the wheel's cylinder, SLOT_THICKNESS / 2 +
      // WHEEL_AXEL_OFFSET from the plate's centre (PassiveWheelModel.cpp:75), i.e. x = 1.5 + 4.625 = 6.125;
      // no offset or attitude (the render model sets none, PassiveWheelRenderModel.cpp:101-110); rescaled by
      // (r / 40, r / 40, 1) (PassiveWheelRenderModel.cpp:74-80). Centre (0, 0, 1.5): exactly the simulated
      // 3 mm wheel. Its hole (9 mm radius) is wider than the simulated 5 mm axle: it turns loose on it.
      const double s = radius / 40.0;
      const Vector3d scale{s, s, 1};
      const double centre = kT + 1000.0 * dims::kWheelAxleOffset;
      const Isometry3d t = onCylinder({centre, 0, 0}, Vector3d::Zero(), kIdentity, {0, 0, 1.5}, scale);
      return {piece("PassiveRotation_Wheel.stl", "child", 1, t, kParentFaceDown, scale)};
    }
    default:
      return {};
  }
}

std::vector<ScadPiece> scadBarPieces(const std::filesystem::path& openscad, double lengthMetres,
                                     double tiltRad) {
  const double tiltDeg = tiltRad * 180.0 / std::numbers::pi;
  ScratchDir dir("recolab-openscad");
  std::vector<ScadPiece> out;
  // Part B (parent side): plate on z = 0, 34 × 34 mm from the origin; the joint's cylinder along +y at
  // x = 17, z = 7.5 (= the simulated cylinder centre); rotate([0, alpha, 0]) turns the tongue from +z
  // towards +x. On the part frame: file (x, y, z) -> (z, y − 17, 17 − x), so +z is the part's +x, +y its +y,
  // and alpha = the tilt (positive: the bar points down, −z).
  // Part A (child side): plate on z = 0, hollow shaft of length + 1.5 mm along +z slid over part B's tongue;
  // on the child slot frame: file (x, y, z) -> (−z, y − 17, x − 17).
  struct Half {
    const char* templ;
    const char* call;
    const char* piece;
  };
  const std::string lengthArg = number(lengthMetres);
  const std::string alphaArg = number(tiltDeg);
  for (const Half& h : {Half{"ParametricPartBTemplate.scad", "partB", "parent"},
                        Half{"ParametricPartATemplate.scad", "partA", "child"}}) {
    const std::string piece = h.piece;
    std::filesystem::copy_file(dataFile(std::string(kRobogenPartsDir) + "/" + h.templ), dir.path / h.templ,
                               std::filesystem::copy_options::overwrite_existing);
    const std::string scad = piece + ".scad";
    {
      std::ofstream f(dir.path / scad);
      f << "// ReCoLab: RoboGen's parametric bar, " << piece << " half\n"
        << "use <" << h.templ << ">\n"
        << h.call << "(" << (piece == "parent" ? alphaArg : lengthArg + ", 0") << ");\n";
    }
    runOpenScad(openscad, dir.path, scad, piece + ".stl");
    ScadPiece p;
    p.mesh = readMesh(dir.path / (piece + ".stl"));
    p.design.file = h.templ;
    p.design.piece = piece;
    p.design.link = 0;
    p.design.printFromFile = Matrix3d::Identity();  // the templates put the plate on the bed
    if (piece == "parent") {
      p.design.partFromFile.linear() = rows(0, 0, 1, 0, 1, 0, -1, 0, 0);
      p.design.partFromFile.translation() = Vector3d(0, -17, 17);
    } else {
      // The child slot frame (mm) as geometry.cpp builds it: cylinder centre at x = 7.5, bar of L + 5 mm
      // turned by the tilt about +y, end plate 1.5 mm.
      const Matrix3d rot = Eigen::AngleAxisd(tiltRad, Vector3d::UnitY()).toRotationMatrix();
      Isometry3d slot = Isometry3d::Identity();
      slot.linear() = rot;
      slot.translation() = Vector3d(7.5, 0, 0) + rot * Vector3d(1000.0 * lengthMetres + 5.0 + kT, 0, 0);
      Isometry3d slotFromFile = Isometry3d::Identity();
      slotFromFile.linear() = rows(0, 0, -1, 0, 1, 0, 1, 0, 0);
      slotFromFile.translation() = Vector3d(0, -17, -17);
      p.design.partFromFile = slot * slotFromFile;
    }
    out.push_back(std::move(p));
  }
  return out;
}

Mesh scadUnion(const std::filesystem::path& openscad, const std::vector<Mesh>& meshes) {
  ScratchDir dir("recolab-openscad");
  std::ofstream f(dir.path / "union.scad");
  f << "// ReCoLab: the assembled robot, one solid\nunion() {\n";
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const std::string name = "p" + std::to_string(i) + ".stl";
    writeStl(dir.path / name, meshes[i], name);
    f << "  import(\"" << name << "\");\n";
  }
  f << "}\n";
  f.close();
  runOpenScad(openscad, dir.path, "union.scad", "union.stl");
  return readMesh(dir.path / "union.stl");
}

}  // namespace recolab::exporter

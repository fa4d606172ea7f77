// SPDX-License-Identifier: GPL-3.0-or-later
// Printed pieces and the assembled robot, from the simulated part geometry.

#include "recolab/export/cad.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/export/designs.hpp"

namespace recolab::exporter {

namespace {

using body::dims::kServoHeight;
using body::dims::kServoLength;
using body::dims::kServoWidth;
using body::dims::kSlotWidth;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kSameSize = 1e-12;  // m: box sizes equal to the servo's within this are the servo
constexpr double kClipSlack = 1e-6;  // mm: pieces reaching further than this behind their face are clipped
constexpr double kClipExtent = 1e4;  // mm: half size of the clipping box (larger than any robot)

SolidBox solidBox(const Isometry3d& pose, const body::Box& b) {
  SolidBox s;
  s.center = kMillimetresPerMetre * (pose * b.center);
  s.axes = pose.linear() * b.axes;
  s.halfExtents = kMillimetresPerMetre * b.halfExtents;
  return s;
}

// A key recess behind a connection face: `face` has its origin on the face (metres) and +x pointing out.
SolidBox recess(const Isometry3d& face) {
  SolidBox s;
  s.axes = face.linear();
  s.center = kMillimetresPerMetre * face.translation() + s.axes * Vector3d(-kRecessDepth / 2, 0, 0);
  s.halfExtents = {kRecessDepth / 2, kRecessEdge / 2, kRecessEdge / 2};
  return s;
}

bool brickLike(body::PartType t) {
  return body::isCore(t) || t == body::PartType::FixedBrick;
}

// How far a brick's faces stand out of its slot points (RoboGen's slots sit a plate's thickness inside the
// faces, where the child's slot plate goes).
constexpr double kBrickFaceOffset = body::dims::kBrickSize / 2 - body::dims::kBrickSlotDepth;

// The parent-side face of a part, facing −x: the x = 0 plane of its frame, or for a brick its face, a plate
// thickness behind its slot point.
Isometry3d parentFace(body::PartType type) {
  Isometry3d f = Isometry3d::Identity();
  if (type == body::PartType::FixedBrick) f.translate(Vector3d(-kBrickFaceOffset, 0, 0));
  f.rotate(Eigen::AngleAxisd(std::numbers::pi, Vector3d::UnitZ()));
  return f;
}

// A child connection face of a part: its slot frame, moved out to the face for a brick.
Isometry3d childFace(body::PartType type, const Isometry3d& slot) {
  Isometry3d f = slot;
  if (brickLike(type)) f.translate(Vector3d(kBrickFaceOffset, 0, 0));
  return f;
}

// The pocket in a brick where a child's (or its parent's) slot plate sits: a slot plate between `face`
// (origin on the slot point, +x out) and a plate thickness further out.
SolidBox platePocket(const Isometry3d& face) {
  SolidBox s;
  s.axes = face.linear();
  const double t = kMillimetresPerMetre * body::dims::kSlotThickness;
  s.center = kMillimetresPerMetre * face.translation() + s.axes * Vector3d(t / 2, 0, 0);
  s.halfExtents = {t / 2, kMillimetresPerMetre * kSlotWidth / 2, kMillimetresPerMetre * kSlotWidth / 2};
  return s;
}

double minX(const SolidBox& b) {
  return b.center.x() - b.axes.row(0).cwiseAbs().dot(b.halfExtents);
}

}  // namespace

// The servo is a bought component: it is simulated but not printed.
bool isServo(const body::Box& b) {
  using body::dims::kRotServoHeight, body::dims::kRotServoLength, body::dims::kRotServoWidth;
  const Vector3d size = 2.0 * b.halfExtents;
  return (size - Vector3d(kServoLength, kServoWidth, kServoHeight)).cwiseAbs().maxCoeff() < kSameSize ||
         (size - Vector3d(kRotServoLength, kRotServoWidth, kRotServoHeight)).cwiseAbs().maxCoeff() <
             kSameSize;
}

std::shared_ptr<const Mesh> DesignMeshCache::mesh(const std::filesystem::path& file) {
  std::promise<std::shared_ptr<const Mesh>> promise;
  std::shared_future<std::shared_ptr<const Mesh>> future;
  {
    const std::lock_guard lock(mutex_);
    const auto it = meshes_.find(file);
    if (it != meshes_.end()) {
      future = it->second;
    } else {
      meshes_.emplace(file, promise.get_future().share());
      ++reads_;
    }
  }
  if (future.valid()) return future.get();  // read (or being read) by another call
  try {
    auto mesh = std::make_shared<const Mesh>(readMesh(file));
    promise.set_value(mesh);
    return mesh;
  } catch (...) {
    {
      const std::lock_guard lock(mutex_);
      meshes_.erase(file);  // not kept: the next call tries again
    }
    promise.set_exception(std::current_exception());  // callers waiting for this read get the error
    throw;
  }
}

int DesignMeshCache::reads() const {
  const std::lock_guard lock(mutex_);
  return reads_;
}

int DesignMeshCache::size() const {
  const std::lock_guard lock(mutex_);
  return static_cast<int>(meshes_.size());
}

void preloadDesigns(DesignMeshCache& cache) {
  for (const body::PartSpec& spec : body::partCatalogue()) {
    for (const DesignPiece& d : robogenDesigns(spec.type)) {
      try {
        cache.mesh(dataFile(std::string(kRobogenPartsDir) + "/" + d.file));
      } catch (const Error&) {
        // left for printedPieces to report for the part that needs it
      }
    }
  }
}

std::string PrintedPiece::fileName(const std::string& robotName) const {
  std::string s = robotName + "-" + partId + "-" + std::string(body::partSpec(type).name);
  if (!piece.empty()) s += "-" + piece;
  return s + ".stl";
}

namespace {

// Puts a piece meshed in its part frame into its print orientation (`printFromPart`, then the bed at z = 0
// and centred on the z axis), recording where it came from.
void toPrintFrame(PrintedPiece& p, const Eigen::Matrix3d& printFromPart, const Isometry3d& partFromMesh) {
  Isometry3d print = Isometry3d::Identity();
  print.linear() = printFromPart * partFromMesh.linear();  // rotation: mesh to part to print frame
  Mesh m = p.mesh;
  m.transform(print);
  const Bounds b = bounds(m);
  Isometry3d centre = Isometry3d::Identity();
  centre.translation() = Vector3d(-(b.min.x() + b.max.x()) / 2, -(b.min.y() + b.max.y()) / 2, -b.min.z());
  m.transform(centre);
  p.mesh = std::move(m);
  // print frame -> mesh frame -> part frame
  p.partFromPrint = partFromMesh * (centre * print).inverse();
}

// Part frame to print frame for generated pieces: the connection face on the bed (−x for the parent-side
// piece, +x for a hinge's child piece), a brick's bottom (−z).
Eigen::Matrix3d generatedPrintRotation(body::PartType type, int link) {
  Eigen::Matrix3d r;
  if (brickLike(type)) return Eigen::Matrix3d::Identity();
  if (link == 0) {
    r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  } else {
    r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  }
  return r;
}

std::vector<PrintedPiece> generatedPieces(const body::BodyNode& node, const CadOptions& options);
std::vector<PrintedPiece> boxPieces(const body::BodyNode& node, const CadOptions& options,
                                    const std::vector<bool>& links);
std::vector<PrintedPiece> rotatorPieces(const body::BodyNode& node, const CadOptions& options);

std::vector<PrintedPiece> designPieces(const body::BodyNode& node, const CadOptions& options) {
  std::vector<PrintedPiece> out;
  auto add = [&](const DesignPiece& d, Mesh mesh, PieceSource source) {
    PrintedPiece p;
    p.partId = node.id;
    p.type = node.type;
    p.piece = d.piece;
    p.source = source;
    p.design = d.file;
    p.link = d.link;
    for (Vector3d& v : mesh.vertices) v = v.cwiseProduct(d.scale);  // (1, 1, 1) but for wheels and whegs
    p.mesh = std::move(mesh);
    // printFromFile = printFromPart * partFromFile.linear()
    toPrintFrame(p, d.printFromFile * d.partFromFile.linear().transpose(), d.partFromFile);
    p.volume = signedVolume(p.mesh);
    out.push_back(std::move(p));
  };
  if (node.type == body::PartType::ParametricJoint) {
    if (!options.openScadBars) return generatedPieces(node, options);
    const auto exe = findExecutable(options.openscad);
    if (!exe) {
      auto pieces = generatedPieces(node, options);
      for (auto& p : pieces) {
        p.warning = "OpenSCAD not found ('" + options.openscad +
                    "'): parametric bars are ReCoLab's generated pieces, not RoboGen's two-part design; "
                    "install Debian's package 'openscad'";
      }
      return pieces;
    }
    const body::BarParams bp = body::barParams(node.params);
    for (auto& sp : scadBarPieces(*exe, bp.length, bp.tiltRad))
      add(sp.design, std::move(sp.mesh), PieceSource::OpenScad);
    return out;
  }
  const body::PartGeometry g = body::partGeometry(node.type, node.params);
  std::vector<bool> uncovered(g.links.size(), true);
  for (const DesignPiece& d : robogenDesigns(node.type, node.params)) {
    const std::filesystem::path file = dataFile(std::string(kRobogenPartsDir) + "/" + d.file);
    add(d, options.designCache ? Mesh(*options.designCache->mesh(file)) : readMesh(file),
        PieceSource::RobogenDesign);
    uncovered.at(static_cast<std::size_t>(d.link)) = false;
  }
  // A link without a design (a rotational part's parent-side plate): ReCoLab's piece of its boxes.
  if (std::find(uncovered.begin(), uncovered.end(), true) != uncovered.end()) {
    for (auto& p : boxPieces(node, options, uncovered)) out.push_back(std::move(p));
  }
  return out;
}

std::vector<PrintedPiece> generatedPieces(const body::BodyNode& node, const CadOptions& options) {
  if (!body::partSpec(node.type).printable) return {};
  return boxPieces(node, options,
                   std::vector<bool>(body::partGeometry(node.type, node.params).links.size(), true));
}

// A generated piece of link `link` meshed from `solid` (part frame, mm), in its print orientation.
PrintedPiece solidPiece(const body::BodyNode& node, int link, bool twoPieces, const Solid& solid,
                        const CadOptions& options) {
  PrintedPiece p;
  p.partId = node.id;
  p.type = node.type;
  if (twoPieces) p.piece = link == 0 ? "parent" : "child";
  p.link = link;
  p.mesh = meshSolid(solid, options.meshing);
  toPrintFrame(p, generatedPrintRotation(node.type, p.link), Isometry3d::Identity());
  p.volume = signedVolume(p.mesh);
  return p;
}

// ReCoLab's pieces of the simulated boxes (servos left out) of the links marked in `links`.
std::vector<PrintedPiece> boxPieces(const body::BodyNode& node, const CadOptions& options,
                                    const std::vector<bool>& links) {
  std::vector<PrintedPiece> out;
  const body::PartGeometry g = body::partGeometry(node.type, node.params);
  const Isometry3d identity = Isometry3d::Identity();
  for (std::size_t li = 0; li < g.links.size(); ++li) {
    if (!links.at(li)) continue;
    Solid solid;
    for (const auto& b : g.links[li].boxes) {
      if (!isServo(b)) solid.add.push_back(solidBox(identity, b));
    }
    if (solid.add.empty()) continue;
    if (options.recesses) {
      if (li == 0 && !body::isCore(node.type)) solid.cut.push_back(recess(parentFace(node.type)));
      for (std::size_t s = 0; s < g.childSlots.size(); ++s) {
        if (static_cast<std::size_t>(g.childSlotLink[s]) == li)
          solid.cut.push_back(recess(childFace(node.type, g.childSlots[s])));
      }
    }
    // A tilted knuckle can reach behind the connection face, into the parent; the printed piece stops at the
    // face within the slot's footprint (elsewhere, e.g. a fully tilted end plate, nothing is cut).
    if (li == 0 && node.type == body::PartType::ParametricJoint) {
      bool behind = false;
      for (const auto& b : solid.add) behind = behind || minX(b) < -kClipSlack;
      if (behind) {
        SolidBox clip;
        clip.center = {-kClipExtent, 0, 0};
        clip.halfExtents = {kClipExtent, kMillimetresPerMetre * kSlotWidth / 2,
                            kMillimetresPerMetre * kSlotWidth / 2};
        solid.cut.push_back(clip);
      }
    }
    out.push_back(solidPiece(node, static_cast<int>(li), g.links.size() == 2, solid, options));
  }
  return out;
}

// An axis-aligned box of the part frame between two corners (mm).
SolidBox between(const Vector3d& lo, const Vector3d& hi) {
  SolidBox s;
  s.center = (lo + hi) / 2;
  s.halfExtents = (hi - lo) / 2;
  return s;
}

// The rotator's two pieces. RoboGen has no printable file for it (designs.cpp), so both are ReCoLab's,
// built on the simulated boxes (geometry.cpp: plate x 0..1.5, servo 1.5..38.3, turning plate 29.3..38.3)
// for a continuous-rotation servo of the active hinge's size (ReCoLab drives a rotator as one, docs/export.md
// Arduino). "parent": the slot plate and a sleeve that holds the servo standing on the plate, its output
// shaft along +x: a pocket of the hinge's servo box across its shaft (kServoLength x kServoHeight, 27.5 x
// 16.25 mm, and 0.2 mm play) in 2 mm walls, up to x = 28.5 (the height of RoboGen's holder,
// models/ActiveRotation_Motor_Holder.stl: its plate and holder span 28.5 mm), 0.8 mm short of the turning
// plate; a cable slot at its foot. "child": the simulated turning plate (9 x 34 x 34 mm, its outer face on
// the servo's far end: RotateJointModel.cpp:43-44, 71-72), with a pocket for the servo's horn and the
// shaft's boss on its servo side (the horn is screwed into the plate through its own holes, pilot holes
// below the pocket), a hole through the middle to reach the screw that holds the horn on the shaft, and the
// child's key recess on its outer face (the child's slot, x = 38.3).
std::vector<PrintedPiece> rotatorPieces(const body::BodyNode& node, const CadOptions& options) {
  constexpr double kWall = 2.0;         // sleeve walls, mm
  constexpr double kFit = 0.2;          // clearance round the servo, each side, mm
  constexpr double kSleeveTop = 28.5;   // RoboGen's holder height (plate included), mm
  constexpr double kHornSpan = 24.0;    // a servo's cross horn, arm tip to arm tip, mm
  constexpr double kHornArm = 6.0;      // its arms' width, mm
  constexpr double kHornDepth = 2.0;    // pocket depth for the arms, mm
  constexpr double kBoss = 8.0;         // the horn's hub on the shaft, square, mm
  constexpr double kBossDepth = 4.2;    // pocket depth for the hub (the shaft's boss above the case), mm
  constexpr double kScrewHole = 3.0;    // through the plate's middle: the horn screw's access, mm
  constexpr double kPilot = 1.5;        // the horn's screws into the plate, mm
  constexpr double kPilotDepth = 3.0;   // below the arms' pocket, mm
  constexpr double kPilotAt = 8.0;      // from the axis, on one arm, mm
  constexpr double kCableSlot = 8.0;    // wide (y), mm
  constexpr double kCableHeight = 5.0;  // above the plate (x), mm
  const double t = kMillimetresPerMetre * body::dims::kSlotThickness;  // 1.5
  const double w = kMillimetresPerMetre * body::dims::kSlotWidth / 2;  // 17
  const double py = kMillimetresPerMetre * kServoLength / 2 + kFit;    // pocket half sizes: 13.95
  const double pz = kMillimetresPerMetre * kServoHeight / 2 + kFit;    // 8.325
  const body::PartGeometry g = body::partGeometry(node.type, node.params);
  std::vector<PrintedPiece> out;
  {
    Solid s;
    s.add.push_back(between({0, -w, -w}, {t, w, w}));
    s.add.push_back(between({t, -py - kWall, -pz - kWall}, {kSleeveTop, py + kWall, pz + kWall}));
    s.cut.push_back(between({t, -py, -pz}, {kSleeveTop + 1.0, py, pz}));
    s.cut.push_back(
        between({t, -kCableSlot / 2, -pz - kWall - 1.0}, {t + kCableHeight, kCableSlot / 2, -pz}));
    if (options.recesses) s.cut.push_back(recess(parentFace(node.type)));
    out.push_back(solidPiece(node, 0, true, s, options));
  }
  {
    const body::Box& plate = g.links.at(1).boxes.at(0);
    const Vector3d c = kMillimetresPerMetre * plate.center;
    const Vector3d e = kMillimetresPerMetre * plate.halfExtents;
    const double lo = c.x() - e.x(), hi = c.x() + e.x();  // 29.3, 38.3
    Solid s;
    s.add.push_back(between(c - e, c + e));
    const double a = kHornSpan / 2, b = kHornArm / 2, h = kBoss / 2, q = kScrewHole / 2, p = kPilot / 2;
    s.cut.push_back(between({lo - 1.0, -a, -b}, {lo + kHornDepth, a, b}));
    s.cut.push_back(between({lo - 1.0, -b, -a}, {lo + kHornDepth, b, a}));
    s.cut.push_back(between({lo - 1.0, -h, -h}, {lo + kBossDepth, h, h}));
    s.cut.push_back(between({lo - 1.0, -q, -q}, {hi + 1.0, q, q}));
    for (const double y : {-kPilotAt, kPilotAt})
      s.cut.push_back(between({lo, y - p, -p}, {lo + kHornDepth + kPilotDepth, y + p, p}));
    if (options.recesses) s.cut.push_back(recess(childFace(node.type, g.childSlots.at(0))));
    out.push_back(solidPiece(node, 1, true, s, options));
  }
  return out;
}

}  // namespace

const char* pieceSourceName(PieceSource source) {
  switch (source) {
    case PieceSource::Generated:
      return "ReCoLab generated box piece";
    case PieceSource::RobogenDesign:
      return "RoboGen design";
    case PieceSource::OpenScad:
      return "RoboGen parametric template (OpenSCAD)";
  }
  return "";
}

std::vector<PrintedPiece> printedPieces(const body::BodyNode& node, const CadOptions& options) {
  if (options.robogenDesigns && node.type == body::PartType::Rotator) return rotatorPieces(node, options);
  if (options.robogenDesigns &&
      (node.type == body::PartType::ParametricJoint || !robogenDesigns(node.type).empty()))
    return designPieces(node, options);
  return generatedPieces(node, options);
}

std::vector<PrintedPiece> printedPieces(const body::Body& body, const CadOptions& options) {
  std::vector<PrintedPiece> out;
  for (const body::BodyNode* n : body::preorder(body)) {
    auto pieces = printedPieces(*n, options);
    for (auto& p : pieces) out.push_back(std::move(p));
  }
  return out;
}

Solid simulatedSolid(const body::PartGeometry& geometry) {
  Solid s;
  for (const auto& link : geometry.links) {
    for (const auto& b : link.boxes) s.add.push_back(solidBox(Isometry3d::Identity(), b));
  }
  return s;
}

Mesh assembledMesh(const body::Body& body, const CadOptions& options) {
  const body::Assembly assembly = body::assemble(body);
  Solid all;
  for (const auto& part : assembly.parts) {
    for (const auto& link : part.geometry.links) {
      for (const auto& b : link.boxes) all.add.push_back(solidBox(part.pose, b));
    }
  }
  return meshSolid(all, options.assembly);
}

std::vector<NamedMesh> placedPartMeshes(const body::Body& body, const CadOptions& options) {
  const body::Assembly assembly = body::assemble(body);
  std::vector<NamedMesh> out;
  for (const auto& part : assembly.parts) {
    Solid solid = simulatedSolid(part.geometry);
    // As RoboGen models them, slot plates of a brick's neighbours sit inside the brick: each part here
    // leaves those pockets to the plate, so the parts tile the assembled robot without overlapping.
    if (brickLike(part.node->type)) {
      for (const auto& child : part.node->children) {
        if (brickLike(child.type)) continue;  // two bricks meet face to face (RoboGen's 3 mm gap)
        solid.cut.push_back(
            platePocket(part.geometry.childSlots.at(static_cast<std::size_t>(child.parentSlot))));
      }
      if (part.parentIndex >= 0 &&
          !brickLike(assembly.parts[static_cast<std::size_t>(part.parentIndex)].node->type)) {
        Isometry3d face = Isometry3d::Identity();
        face.rotate(Eigen::AngleAxisd(std::numbers::pi, Vector3d::UnitZ()));
        solid.cut.push_back(platePocket(face));
      }
    }
    Mesh m = meshSolid(solid, options.meshing);
    Isometry3d pose = part.pose;
    pose.translation() *= kMillimetresPerMetre;
    m.transform(pose);
    out.push_back({part.node->id, std::move(m)});
  }
  return out;
}

std::vector<NamedMesh> placedPieceMeshes(const body::Body& body, const std::vector<PrintedPiece>& pieces,
                                         const CadOptions& options) {
  const body::Assembly assembly = body::assemble(body);
  std::vector<NamedMesh> out;
  for (const auto& part : assembly.parts) {
    Isometry3d pose = part.pose;
    pose.translation() *= kMillimetresPerMetre;
    Mesh m;
    for (const auto& p : pieces) {
      if (p.partId != part.node->id) continue;
      Mesh placed = p.mesh;
      placed.transform(pose * p.partFromPrint);
      m.append(placed);
    }
    const bool printed = !m.triangles.empty();
    if (!printed) {
      m = meshSolid(simulatedSolid(part.geometry), options.meshing);  // its servo included
      m.transform(pose);
    }
    out.push_back({part.node->id, std::move(m)});
    if (!printed || !body::isMotor(part.node->type)) continue;
    for (const auto& link : part.geometry.links) {
      for (const auto& b : link.boxes) {
        if (!isServo(b)) continue;
        Solid servo;
        servo.add.push_back(solidBox(Isometry3d::Identity(), b));
        Mesh sm = meshSolid(servo, options.meshing);
        sm.transform(pose);
        out.push_back({part.node->id + "-servo", std::move(sm)});
      }
    }
  }
  return out;
}

CadFiles writeCad(const std::filesystem::path& dir, const body::Body& body, const std::string& robotName,
                  const std::vector<PrintedPiece>& pieces, const CadOptions& options) {
  auto requireClosed = [](const Mesh& m, const std::string& what) {
    const MeshCheck c = checkMesh(m);
    if (!c.closedManifold()) throw Error(what + ": mesh is not closed and manifold (" + c.describe() + ")");
  };
  CadFiles files;
  for (const auto& p : pieces) {
    const auto file = dir / p.fileName(robotName);
    requireClosed(p.mesh, file.string());
    writeStl(file, p.mesh, robotName + "-" + p.partId);
    files.pieces.push_back(file);
    if (!p.warning.empty() &&
        std::find(files.warnings.begin(), files.warnings.end(), p.warning) == files.warnings.end())
      files.warnings.push_back(p.warning);
  }
  files.assemblyStl = dir / (robotName + "-assembly.stl");
  files.assemblyObj = dir / (robotName + "-assembly.obj");
  if (!options.robogenDesigns) {
    const Mesh assembly = assembledMesh(body, options);
    requireClosed(assembly, files.assemblyStl.string());
    writeStl(files.assemblyStl, assembly, robotName + "-assembly");
    writeObj(files.assemblyObj, placedPartMeshes(body, options));
    return files;
  }
  const std::vector<NamedMesh> objects = placedPieceMeshes(body, pieces, options);
  writeObj(files.assemblyObj, objects);
  std::optional<Mesh> fused;
  if (const auto exe = findExecutable(options.openscad)) {
    std::vector<Mesh> meshes;
    meshes.reserve(objects.size());
    for (const auto& o : objects) meshes.push_back(o.mesh);
    try {
      Mesh u = scadUnion(*exe, meshes);
      const MeshCheck c = checkMesh(u);
      if (c.closedManifold()) {
        fused = std::move(u);
        files.assemblyFromPieces = true;
      } else {
        files.warnings.push_back(files.assemblyStl.string() +
                                 ": OpenSCAD's union of the parts is not a closed manifold (" + c.describe() +
                                 "); the fused assembly is the simulated boxes");
      }
    } catch (const Error& e) {
      // OpenSCAD's log is long: its first error line says enough.
      std::string why = e.what();
      if (const auto at = why.find("ERROR:"); at != std::string::npos) why = why.substr(at);
      why = why.substr(0, why.find('\n'));
      files.warnings.push_back("OpenSCAD could not fuse the printed parts (" + why +
                               "): " + files.assemblyStl.filename().string() +
                               " is the simulated boxes; the OBJ has the printed parts");
    }
  } else {
    files.warnings.push_back("OpenSCAD not found ('" + options.openscad +
                             "'): " + files.assemblyStl.filename().string() +
                             " is the simulated boxes, not the union of the printed parts; install Debian's "
                             "package 'openscad'");
  }
  if (!fused) fused = assembledMesh(body, options);
  requireClosed(*fused, files.assemblyStl.string());
  writeStl(files.assemblyStl, *fused, robotName + "-assembly");
  return files;
}

}  // namespace recolab::exporter

// Printed pieces and the assembled robot, from the simulated part geometry.

#include "recolab/export/cad.hpp"

#include <cmath>
#include <numbers>

#include "recolab/common/error.hpp"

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

// The servo is a bought component: it is simulated but not printed.
bool isServo(const body::Box& b) {
  return (2.0 * b.halfExtents - Vector3d(kServoLength, kServoWidth, kServoHeight)).cwiseAbs().maxCoeff() <
         kSameSize;
}

// A key recess behind a connection face: `face` has its origin on the face (metres) and +x pointing out.
SolidBox recess(const Isometry3d& face) {
  SolidBox s;
  s.axes = face.linear();
  s.center = kMillimetresPerMetre * face.translation() + s.axes * Vector3d(-kRecessDepth / 2, 0, 0);
  s.halfExtents = {kRecessDepth / 2, kRecessEdge / 2, kRecessEdge / 2};
  return s;
}

// The parent-side face of every part is the x = 0 plane of its frame, facing −x.
Isometry3d parentFace() {
  Isometry3d f = Isometry3d::Identity();
  f.rotate(Eigen::AngleAxisd(std::numbers::pi, Vector3d::UnitZ()));
  return f;
}

double minX(const SolidBox& b) {
  return b.center.x() - b.axes.row(0).cwiseAbs().dot(b.halfExtents);
}

}  // namespace

std::string PrintedPiece::fileName(const std::string& robotName) const {
  std::string s = robotName + "-" + partId + "-" + std::string(body::partSpec(type).name);
  if (!piece.empty()) s += "-" + piece;
  return s + ".stl";
}

std::vector<PrintedPiece> printedPieces(const body::BodyNode& node, const CadOptions& options) {
  std::vector<PrintedPiece> out;
  if (!body::partSpec(node.type).printable) return out;
  const body::PartGeometry g = body::partGeometry(node.type, node.params);
  const Isometry3d identity = Isometry3d::Identity();
  for (std::size_t li = 0; li < g.links.size(); ++li) {
    Solid solid;
    for (const auto& b : g.links[li].boxes) {
      if (!isServo(b)) solid.add.push_back(solidBox(identity, b));
    }
    if (solid.add.empty()) continue;
    if (options.recesses) {
      if (li == 0) solid.cut.push_back(recess(parentFace()));
      for (std::size_t s = 0; s < g.childSlots.size(); ++s) {
        if (static_cast<std::size_t>(g.childSlotLink[s]) == li) solid.cut.push_back(recess(g.childSlots[s]));
      }
    }
    // A tilted knuckle can reach behind the connection face, into the parent; the printed piece stops at the
    // face within the slot's footprint (elsewhere, e.g. a fully tilted end plate, nothing is cut).
    if (li == 0) {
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
    PrintedPiece p;
    p.partId = node.id;
    p.type = node.type;
    if (g.links.size() == 2) p.piece = li == 0 ? "parent" : "child";
    p.mesh = meshSolid(solid, options.meshing);
    p.volume = signedVolume(p.mesh);
    out.push_back(std::move(p));
  }
  return out;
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
    Mesh m = meshSolid(simulatedSolid(part.geometry), options.meshing);
    Isometry3d pose = part.pose;
    pose.translation() *= kMillimetresPerMetre;
    m.transform(pose);
    out.push_back({part.node->id, std::move(m)});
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
  }
  const Mesh assembly = assembledMesh(body, options);
  files.assemblyStl = dir / (robotName + "-assembly.stl");
  requireClosed(assembly, files.assemblyStl.string());
  writeStl(files.assemblyStl, assembly, robotName + "-assembly");
  files.assemblyObj = dir / (robotName + "-assembly.obj");
  writeObj(files.assemblyObj, placedPartMeshes(body, options));
  return files;
}

}  // namespace recolab::exporter

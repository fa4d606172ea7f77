// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh utilities: bounds, volume, topology check, and the STL/OBJ writers (Assimp).

#include "recolab/export/mesh.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "recolab/common/error.hpp"

namespace recolab::exporter {

namespace {

// Triangles with a cross product shorter than this (mm²) have no area.
constexpr double kZeroArea = 1e-12;

std::uint64_t edgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

// A scene owning its meshes; aiScene's destructor frees everything it points to.
std::unique_ptr<aiScene> makeScene(std::size_t meshCount) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("root");
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial();
  scene->mNumMaterials = 1;
  scene->mMeshes = new aiMesh*[meshCount];
  scene->mNumMeshes = static_cast<unsigned>(meshCount);
  for (std::size_t i = 0; i < meshCount; ++i) scene->mMeshes[i] = nullptr;
  return scene;
}

// An Assimp mesh; with `flat` every triangle gets its own three vertices carrying the facet normal, so
// exporters that average vertex normals per facet (STL) write the exact facet normal.
aiMesh* toAiMesh(const Mesh& mesh, const std::string& name, bool flat) {
  auto* m = new aiMesh();
  m->mName = aiString(name);
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mMaterialIndex = 0;
  const auto nt = mesh.triangles.size();
  if (flat) {
    m->mNumVertices = static_cast<unsigned>(3 * nt);
    m->mVertices = new aiVector3D[3 * nt];
    m->mNormals = new aiVector3D[3 * nt];
  } else {
    m->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
    m->mVertices = new aiVector3D[mesh.vertices.size()];
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const auto& v = mesh.vertices[i];
      m->mVertices[i] =
          aiVector3D(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
    }
  }
  m->mNumFaces = static_cast<unsigned>(nt);
  m->mFaces = new aiFace[nt];
  for (std::size_t f = 0; f < nt; ++f) {
    const auto& t = mesh.triangles[f];
    aiFace& face = m->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    if (flat) {
      const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
      const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
      const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      for (unsigned k = 0; k < 3; ++k) {
        const auto vi = static_cast<unsigned>(3 * f + k);
        const Eigen::Vector3d& v = mesh.vertices[static_cast<std::size_t>(t[k])];
        m->mVertices[vi] =
            aiVector3D(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
        m->mNormals[vi] =
            aiVector3D(static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()));
        face.mIndices[k] = vi;
      }
    } else {
      for (unsigned k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(t[k]);
    }
  }
  return m;
}

void exportScene(const aiScene& scene, const char* format, const std::filesystem::path& file) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format, file.string()) != aiReturn_SUCCESS) {
    throw Error(file.string() + ": cannot write mesh: " + exporter.GetErrorString());
  }
}

}  // namespace

Mesh readMesh(const std::filesystem::path& file) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    throw Error(file.string() + ": cannot read mesh: " + importer.GetErrorString());
  }
  Mesh out;
  std::map<std::array<float, 3>, int> index;  // exact float coordinates, as an STL stores them
  auto vertex = [&](const aiVector3D& v) {
    const std::array<float, 3> key{v.x, v.y, v.z};
    auto [it, added] = index.try_emplace(key, static_cast<int>(out.vertices.size()));
    if (added) out.vertices.emplace_back(v.x, v.y, v.z);
    return it->second;
  };
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      const std::array<int, 3> t{vertex(m->mVertices[face.mIndices[0]]),
                                 vertex(m->mVertices[face.mIndices[1]]),
                                 vertex(m->mVertices[face.mIndices[2]])};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      out.triangles.push_back(t);
    }
  }
  if (out.triangles.empty()) throw Error(file.string() + ": the mesh has no triangles");
  return out;
}

void Mesh::append(const Mesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

void Mesh::transform(const Eigen::Isometry3d& pose) {
  for (auto& v : vertices) v = pose * v;
}

Bounds bounds(const Mesh& mesh) {
  Bounds b;
  if (mesh.vertices.empty()) return b;
  b.min = b.max = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    b.min = b.min.cwiseMin(v);
    b.max = b.max.cwiseMax(v);
  }
  return b;
}

namespace {
// Sum of f(a, b, c) over the triangles' corners.
template <class F>
double sumOverTriangles(const Mesh& mesh, F f) {
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    sum += f(mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
             mesh.vertices[static_cast<std::size_t>(t[2])]);
  }
  return sum;
}
}  // namespace

double signedVolume(const Mesh& mesh) {
  return sumOverTriangles(mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c) { return a.dot(b.cross(c)); }) /
         6.0;
}

double surfaceArea(const Mesh& mesh) {
  return sumOverTriangles(mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c) { return (b - a).cross(c - a).norm(); }) /
         2.0;
}

bool MeshCheck::closedManifold() const {
  return triangles > 0 && degenerateTriangles == 0 && boundaryEdges == 0 && nonManifoldEdges == 0 &&
         misorientedEdges == 0 && volume > 0.0;
}

std::string MeshCheck::describe() const {
  std::ostringstream s;
  s << triangles << " triangles, " << vertices << " vertices, " << edges << " edges, " << shells
    << " shell(s), "
    << "Euler " << euler << ", volume " << volume << " mm3, " << degenerateTriangles << " degenerate, "
    << boundaryEdges << " boundary edges, " << nonManifoldEdges << " non-manifold edges, " << misorientedEdges
    << " misoriented edges";
  return s.str();
}

MeshCheck checkMesh(const Mesh& mesh) {
  MeshCheck r;
  r.triangles = static_cast<int>(mesh.triangles.size());
  r.volume = signedVolume(mesh);
  // Directed edge uses; an undirected edge is closed when used once in each direction.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  std::vector<char> used(mesh.vertices.size(), 0);
  UnionFind shells(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const auto& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const auto& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || (b - a).cross(c - a).norm() < kZeroArea) {
      ++r.degenerateTriangles;
    }
    for (int k = 0; k < 3; ++k) {
      const int u = t[static_cast<std::size_t>(k)], v = t[static_cast<std::size_t>((k + 1) % 3)];
      ++directed[edgeKey(u, v)];
      used[static_cast<std::size_t>(u)] = 1;
      shells.unite(u, v);
    }
  }
  for (const auto& [key, count] : directed) {
    const int u = static_cast<int>(key >> 32), v = static_cast<int>(key & 0xffffffffu);
    const auto rev = directed.find(edgeKey(v, u));
    const int back = rev == directed.end() ? 0 : rev->second;
    if (u > v && back > 0) continue;  // counted from the other direction
    ++r.edges;
    const int total = count + back;
    if (total == 1)
      ++r.boundaryEdges;
    else if (total > 2)
      ++r.nonManifoldEdges;
    else if (count != 1 || back != 1)
      ++r.misorientedEdges;
  }
  std::vector<char> root(mesh.vertices.size(), 0);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!used[i]) continue;
    ++r.vertices;
    const auto rt = static_cast<std::size_t>(shells.find(static_cast<int>(i)));
    if (!root[rt]) {
      root[rt] = 1;
      ++r.shells;
    }
  }
  r.euler = r.vertices - r.edges + r.triangles;
  return r;
}

void writeStl(const std::filesystem::path& file, const Mesh& mesh, const std::string& name) {
  auto scene = makeScene(1);
  scene->mMeshes[0] = toAiMesh(mesh, name, true);
  scene->mRootNode->mName = aiString(name);
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  exportScene(*scene, "stlb", file);
}

void writeObj(const std::filesystem::path& file, const std::vector<NamedMesh>& objects) {
  if (objects.empty()) throw Error(file.string() + ": nothing to write");
  auto scene = makeScene(objects.size());
  auto* root = scene->mRootNode;
  root->mNumChildren = static_cast<unsigned>(objects.size());
  root->mChildren = new aiNode*[objects.size()];
  for (std::size_t i = 0; i < objects.size(); ++i) {
    scene->mMeshes[i] = toAiMesh(objects[i].mesh, objects[i].name, false);
    auto* node = new aiNode(objects[i].name);
    node->mParent = root;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(i)};
    root->mChildren[i] = node;
  }
  exportScene(*scene, "objnomtl", file);
}

}  // namespace recolab::exporter

#include "core/io/mesh_file.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"

namespace parapath {
namespace {

// The file's up axis onto +z by the smallest rotation: y-up turns about x
// ((x, y, z) -> (x, -z, y)), x-up about y ((x, y, z) -> (-z, y, x)).
Point3 ToZUp(Point3 p, UpAxis up) {
  switch (up) {
    case UpAxis::kY:
      return {p.x, -p.z, p.y};
    case UpAxis::kX:
      return {-p.z, p.y, p.x};
    case UpAxis::kZ:
      break;
  }
  return p;
}

// assimp 5.2's PLY reader never returns on a header without an
// "end_header" line (it loops at the end of the file), so such a file is
// refused before assimp sees it.
bool IsPlyWithoutHeaderEnd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  if (in.gcount() < 4 || std::string_view(magic, 3) != "ply" ||
      (magic[3] != '\n' && magic[3] != '\r')) {
    return false;
  }
  constexpr std::string_view kEnd = "end_header";
  std::string window;
  char buffer[4096];
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
    window.append(buffer, static_cast<size_t>(in.gcount()));
    if (window.find(kEnd) != std::string::npos) return false;
    window.erase(0, window.size() - (kEnd.size() - 1));
  }
  return true;
}

}  // namespace

absl::StatusOr<MeshFile> LoadMeshFile(const std::string& path,
                                      const MeshImportOptions& options) {
  if (!(std::isfinite(options.scale) && options.scale > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.scale: must be positive and finite, is ", options.scale));
  }
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) {
    return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  }
  if (std::filesystem::is_directory(status)) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": is a directory, not a mesh file"));
  }

  if (IsPlyWithoutHeaderEnd(path)) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": not a PLY file assimp can read: its header has no end_header"));
  }
  Assimp::Importer importer;
  // Keep the file's own coordinates: assimp would otherwise turn a COLLADA
  // file's declared up axis into +y. options.up_axis says which axis is up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Points and lines are no obstacles: SortByPType drops them.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": not a mesh file assimp can read: ", importer.GetErrorString()));
  }
  MeshFile result;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices >= 3) ++result.source_faces;
    }
  }
  scene = importer.ApplyPostProcessing(
      aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": assimp cannot process it: ", importer.GetErrorString()));
  }

  // Every mesh once per node that places it, through the node's transform
  // composed with its ancestors'.
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack;
  if (scene->mRootNode != nullptr) {
    stack.emplace_back(scene->mRootNode, scene->mRootNode->mTransformation);
  }
  Mesh3& out = result.mesh;
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      stack.emplace_back(node->mChildren[c],
                         transform * node->mChildren[c]->mTransformation);
    }
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
      if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
      const auto base = static_cast<uint32_t>(out.vertices.size());
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D p = transform * mesh->mVertices[v];
        const Point3 q = ToZUp(options.scale * Point3{p.x, p.y, p.z}, options.up_axis);
        if (!IsFinite(q)) {
          return absl::InvalidArgumentError(absl::StrCat(
              path, ": vertex ", v, " of mesh ", node->mMeshes[k], " is not finite"));
        }
        out.vertices.push_back(q);
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;
        const unsigned a = face.mIndices[0];
        const unsigned b = face.mIndices[1];
        const unsigned c = face.mIndices[2];
        if (a == b || b == c || a == c) continue;  // Collapsed by the join.
        out.triangles.insert(out.triangles.end(), {base + a, base + b, base + c});
      }
    }
  }
  if (out.triangles.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": holds no triangles"));
  }
  result.bounds = Aabb3::Empty();
  for (const Point3& p : out.vertices) result.bounds.Extend(p);
  return result;
}

}  // namespace parapath

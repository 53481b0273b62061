// Mesh files (STL ASCII and binary, OBJ, PLY, DAE, and whatever else assimp
// reads) as triangle meshes for a Scene3, read through assimp as MoveIt and
// OMPL.app read them. Polygons with more than three corners are triangulated;
// points and lines are dropped; identical vertices are joined.
//
// Errors are status values naming the file: NOT_FOUND for a missing file,
// INVALID_ARGUMENT for one that assimp cannot read or that holds no
// triangles.
//
// Thread-safe (each call uses its own importer).

#ifndef PARAPATH_CORE_IO_MESH_FILE_H_
#define PARAPATH_CORE_IO_MESH_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/geometry3.h"
#include "core/scene3.h"

namespace parapath {

enum class UpAxis { kZ, kY, kX };

struct MeshImportOptions {
  double scale = 1.0;           // Multiplies every coordinate (e.g. 0.001 for mm files).
  UpAxis up_axis = UpAxis::kZ;  // The file's up axis; it becomes +z.
};

struct MeshFile {
  Mesh3 mesh;               // All of the file's triangles, in the file's node frames.
  Aabb3 bounds;             // Of mesh.vertices.
  size_t source_faces = 0;  // Faces in the file before triangulation.
};

[[nodiscard]] absl::StatusOr<MeshFile> LoadMeshFile(
    const std::string& path, const MeshImportOptions& options = {});

}  // namespace parapath

#endif  // PARAPATH_CORE_IO_MESH_FILE_H_

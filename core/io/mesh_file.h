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
  double scale = 1.0;  // Multiplies every coordinate (e.g. 0.001 for mm files); > 0.
  // The file's up axis; it becomes +z by the smallest rotation: kY maps
  // (x, y, z) to (x, -z, y), kX maps it to (-z, y, x). A COLLADA file's own
  // <up_axis> is not applied (its <unit> is).
  UpAxis up_axis = UpAxis::kZ;
};

struct MeshFile {
  // All of the file's triangles, each mesh once per node that places it,
  // through that node's transform (composed with its ancestors'), then
  // scaled and turned to z-up.
  Mesh3 mesh;
  Aabb3 bounds;             // Of mesh.vertices.
  size_t source_faces = 0;  // Polygons (3+ corners) in the file before triangulation.
};

// Also INVALID_ARGUMENT "options.scale: ..." for a scale that is not
// positive and finite.
[[nodiscard]] absl::StatusOr<MeshFile> LoadMeshFile(
    const std::string& path, const MeshImportOptions& options = {});

}  // namespace parapath

#endif  // PARAPATH_CORE_IO_MESH_FILE_H_

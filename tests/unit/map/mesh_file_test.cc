// Tests of core/io/mesh_file.h on mesh files the test writes itself: binary
// and ASCII STL, OBJ with quads (triangulated) and lines (dropped), PLY, a
// hand-written COLLADA file with node transforms, scale and up axis, and
// corrupt and missing files.

#include "core/io/mesh_file.h"

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

namespace fs = std::filesystem;

class MeshFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           absl::StrCat("parapath_mesh_file_test_", getpid(), "_",
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& bytes) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  }

  fs::path dir_;
};

using Tri = std::array<std::array<float, 3>, 3>;

// The 12 triangles of the unit cube [0, 1]^3, outward.
std::vector<Tri> CubeTriangles() {
  const std::array<std::array<float, 3>, 8> v = {{{0, 0, 0},
                                                  {1, 0, 0},
                                                  {1, 1, 0},
                                                  {0, 1, 0},
                                                  {0, 0, 1},
                                                  {1, 0, 1},
                                                  {1, 1, 1},
                                                  {0, 1, 1}}};
  const std::array<std::array<int, 4>, 6> quads = {{{0, 3, 2, 1},
                                                    {4, 5, 6, 7},
                                                    {0, 1, 5, 4},
                                                    {1, 2, 6, 5},
                                                    {2, 3, 7, 6},
                                                    {3, 0, 4, 7}}};
  std::vector<Tri> out;
  for (const auto& q : quads) {
    out.push_back({v[q[0]], v[q[1]], v[q[2]]});
    out.push_back({v[q[0]], v[q[2]], v[q[3]]});
  }
  return out;
}

std::string BinaryStl(const std::vector<Tri>& triangles) {
  std::string out(80, ' ');
  out.replace(0, 14, "binary-stl-cub");  // Not "solid...", which reads as ASCII.
  const auto n = static_cast<uint32_t>(triangles.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const Tri& t : triangles) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), 12);
    for (const auto& p : t) out.append(reinterpret_cast<const char*>(p.data()), 12);
    out.append(2, '\0');
  }
  return out;
}

std::string AsciiStl(const std::vector<Tri>& triangles) {
  std::string out = "solid test\n";
  for (const Tri& t : triangles) {
    absl::StrAppend(&out, " facet normal 0 0 0\n  outer loop\n");
    for (const auto& p : t)
      absl::StrAppend(&out, "   vertex ", p[0], " ", p[1], " ", p[2], "\n");
    absl::StrAppend(&out, "  endloop\n endfacet\n");
  }
  absl::StrAppend(&out, "endsolid test\n");
  return out;
}

std::set<std::tuple<double, double, double>> VertexSet(const MeshFile& file) {
  std::set<std::tuple<double, double, double>> out;
  for (const Point3& p : file.mesh.vertices) out.insert({p.x, p.y, p.z});
  return out;
}

void ExpectBounds(const MeshFile& file, Point3 min, Point3 max) {
  EXPECT_DOUBLE_EQ(file.bounds.min.x, min.x);
  EXPECT_DOUBLE_EQ(file.bounds.min.y, min.y);
  EXPECT_DOUBLE_EQ(file.bounds.min.z, min.z);
  EXPECT_DOUBLE_EQ(file.bounds.max.x, max.x);
  EXPECT_DOUBLE_EQ(file.bounds.max.y, max.y);
  EXPECT_DOUBLE_EQ(file.bounds.max.z, max.z);
}

// Every triangle has three distinct in-range indices.
void ExpectWellFormed(const MeshFile& file) {
  ASSERT_EQ(file.mesh.triangles.size() % 3, 0u);
  for (size_t t = 0; t < file.mesh.triangles.size(); t += 3) {
    const uint32_t a = file.mesh.triangles[t];
    const uint32_t b = file.mesh.triangles[t + 1];
    const uint32_t c = file.mesh.triangles[t + 2];
    EXPECT_LT(std::max({a, b, c}), file.mesh.vertices.size());
    EXPECT_TRUE(a != b && b != c && a != c);
  }
}

TEST_F(MeshFileTest, BinaryStlCubeHas12Triangles) {
  absl::StatusOr<MeshFile> file =
      LoadMeshFile(Write("cube.stl", BinaryStl(CubeTriangles())));
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(file->mesh.triangles.size(), 36u);
  EXPECT_EQ(file->source_faces, 12u);
  EXPECT_EQ(VertexSet(*file).size(), 8u);
  EXPECT_EQ(file->mesh.vertices.size(), 8u);  // Identical vertices joined.
  ExpectBounds(*file, {0, 0, 0}, {1, 1, 1});
  ExpectWellFormed(*file);
}

TEST_F(MeshFileTest, AsciiStl) {
  const std::vector<Tri> tetra = {{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                  {{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}},
                                  {{{0, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
                                  {{{1, 0, 0}, {0, 0, 1}, {0, 1, 0}}}};
  absl::StatusOr<MeshFile> file = LoadMeshFile(Write("tetra.stl", AsciiStl(tetra)));
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(file->mesh.triangles.size(), 12u);
  EXPECT_EQ(file->mesh.vertices.size(), 4u);
  ExpectBounds(*file, {0, 0, 0}, {1, 1, 1});
  ExpectWellFormed(*file);
}

TEST_F(MeshFileTest, ObjQuadsAreTriangulatedAndLinesDropped) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
      "l 1 7\n";
  absl::StatusOr<MeshFile> file = LoadMeshFile(Write("cube.obj", obj));
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(file->source_faces, 6u);
  EXPECT_EQ(file->mesh.triangles.size(), 36u);
  ExpectBounds(*file, {0, 0, 0}, {1, 1, 1});
  ExpectWellFormed(*file);
}

TEST_F(MeshFileTest, Ply) {
  // A square pyramid: a quad base and four triangles.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nelement face 5\nproperty list uchar int "
      "vertex_indices\nend_header\n"
      "0 0 0\n2 0 0\n2 2 0\n0 2 0\n1 1 3\n"
      "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n";
  absl::StatusOr<MeshFile> file = LoadMeshFile(Write("pyramid.ply", ply));
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(file->source_faces, 5u);
  EXPECT_EQ(file->mesh.triangles.size(), 18u);
  ExpectBounds(*file, {0, 0, 0}, {2, 2, 3});
  ExpectWellFormed(*file);
}

// A COLLADA file with one quad placed by two nodes: one translated, one by a
// full matrix.
std::string Collada(const std::string& up_axis, const std::string& unit) {
  return absl::StrCat(
      R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")",
      unit, R"("/><up_axis>)", up_axis, R"(</up_axis></asset>
  <library_geometries>
    <geometry id="quad" name="quad">
      <mesh>
        <source id="quad-pos">
          <float_array id="quad-pos-array" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
          <technique_common>
            <accessor source="#quad-pos-array" count="4" stride="3">
              <param name="X" type="float"/>
              <param name="Y" type="float"/>
              <param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="quad-vtx"><input semantic="POSITION" source="#quad-pos"/></vertices>
        <polylist count="1">
          <input semantic="VERTEX" source="#quad-vtx" offset="0"/>
          <vcount>4</vcount>
          <p>0 1 2 3</p>
        </polylist>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="a"><translate>10 0 0</translate><instance_geometry url="#quad"/></node>
      <node id="b">
        <matrix>1 0 0 0  0 1 0 5  0 0 1 2  0 0 0 1</matrix>
        <instance_geometry url="#quad"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)");
}

TEST_F(MeshFileTest, ColladaNodeTransformsAreApplied) {
  absl::StatusOr<MeshFile> file = LoadMeshFile(Write("quad.dae", Collada("Z_UP", "1")));
  ASSERT_TRUE(file.ok()) << file.status();
  // The quad twice (one per node), two triangles each.
  EXPECT_EQ(file->mesh.triangles.size(), 12u);
  ExpectBounds(*file, {0, 0, 0}, {11, 6, 2});
  const auto vertices = VertexSet(*file);
  EXPECT_TRUE(vertices.count({10, 0, 0}) == 1 && vertices.count({11, 1, 0}) == 1);
  EXPECT_TRUE(vertices.count({0, 5, 2}) == 1 && vertices.count({1, 6, 2}) == 1);
  ExpectWellFormed(*file);
  // The file's <unit> applies (centimetres here); its <up_axis> does not.
  file = LoadMeshFile(Write("quad_cm_y.dae", Collada("Y_UP", "0.01")));
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_NEAR(file->bounds.max.x, 0.11, 1e-7);  // assimp keeps single precision.
  EXPECT_NEAR(file->bounds.max.y, 0.06, 1e-7);
  EXPECT_NEAR(file->bounds.max.z, 0.02, 1e-7);
  EXPECT_NEAR(file->bounds.min.x, 0, 1e-7);
}

TEST_F(MeshFileTest, ScaleAndUpAxis) {
  const std::string obj = "v 1 2 3\nv 2 2 3\nv 1 3 3\nf 1 2 3\n";
  const std::string path = Write("tri.obj", obj);
  MeshImportOptions options;
  options.scale = 2;
  options.up_axis = UpAxis::kY;  // (x, y, z) -> (x, -z, y).
  absl::StatusOr<MeshFile> file = LoadMeshFile(path, options);
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_TRUE(VertexSet(*file).count({2, -6, 4}) == 1);
  ExpectBounds(*file, {2, -6, 4}, {4, -6, 6});
  options.up_axis = UpAxis::kX;  // (x, y, z) -> (-z, y, x).
  file = LoadMeshFile(path, options);
  ASSERT_TRUE(file.ok());
  EXPECT_TRUE(VertexSet(*file).count({-6, 4, 2}) == 1);
  options.scale = 0;
  EXPECT_EQ(LoadMeshFile(path, options).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(
      absl::StartsWith(LoadMeshFile(path, options).status().message(), "options.scale"));
}

TEST_F(MeshFileTest, CorruptFilesGiveAClearError) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"junk.stl", "this is no mesh at all, just words"},
      {"short.stl", BinaryStl(CubeTriangles()).substr(0, 300)},
      {"junk.dae", "<COLLADA><library_geometries><geometry"},
      {"junk.ply", "ply\nformat ascii 1.0\nelement vertex banana\nend_header\n"},
      // assimp 5.2 would never return on this one (no end_header).
      {"open.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"},
      {"junk.bin", std::string("\x01\x02\x03\x04\x05", 5)},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    const std::string path = Write(name, bytes);
    const absl::Status status = LoadMeshFile(path).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
    EXPECT_TRUE(absl::StartsWith(status.message(), path)) << status;
  }
  // Only lines: no triangles.
  const std::string lines = Write("lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2 3\n");
  const absl::Status status = LoadMeshFile(lines).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_TRUE(absl::StartsWith(status.message(), lines)) << status;
}

TEST_F(MeshFileTest, MissingFileIsNotFound) {
  const std::string path = (dir_ / "none.stl").string();
  const absl::Status status = LoadMeshFile(path).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(status.message(), absl::StrCat(path, ": no such file"));
  EXPECT_EQ(LoadMeshFile(dir_.string()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace parapath

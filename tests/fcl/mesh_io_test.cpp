// Mesh loading: ASCII STL, binary STL, OBJ, and the error strings for bad input.
#include "sbmpo/io/mesh_io.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <Eigen/Geometry>

namespace {

using sbmpo::spacecraft::load_mesh;
using sbmpo::spacecraft::parse_obj;
using sbmpo::spacecraft::parse_stl;
using sbmpo::spacecraft::TriangleMesh;

std::string data_dir() {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "data").string();
}

// A scratch directory private to this test process, removed when the process ends.
struct ScratchDir {
  std::filesystem::path path;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::filesystem::path scratch_dir() {
  static const ScratchDir dir{[] {
    auto d = std::filesystem::temp_directory_path() /
             ("sbmpo_mesh_io_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }()};
  return dir.path;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void expect_unit_cube(const TriangleMesh& m) {
  ASSERT_EQ(m.triangles.size(), 12u);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d::Constant(-0.5)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d::Constant(0.5)));
  // Closed surface: signed volume sum over triangles (divergence theorem) is +-1.
  double vol = 0.0;
  for (const auto& t : m.triangles) {
    for (auto i : t) ASSERT_LT(i, m.vertices.size());
    vol += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  }
  EXPECT_NEAR(std::abs(vol), 1.0, 1e-9);
}

TEST(MeshIo, AsciiStlTetrahedron) {
  TriangleMesh m;
  ASSERT_EQ(load_mesh(data_dir() + "/tetra_ascii.stl", m), "");
  ASSERT_EQ(m.triangles.size(), 4u);
  ASSERT_EQ(m.vertices.size(), 12u);
  double vol = 0.0;
  for (const auto& t : m.triangles) {
    vol += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  }
  EXPECT_NEAR(std::abs(vol), 1.0 / 6.0, 1e-12);
}

TEST(MeshIo, BinaryStlCube) {
  TriangleMesh m;
  ASSERT_EQ(load_mesh(data_dir() + "/cube_binary.stl", m), "");
  expect_unit_cube(m);
}

TEST(MeshIo, BinaryStlWhoseHeaderStartsWithSolid) {
  TriangleMesh m;
  ASSERT_EQ(load_mesh(data_dir() + "/cube_binary_solid_header.stl", m), "");
  expect_unit_cube(m);
}

TEST(MeshIo, ObjCubeWithQuadsAndSlashReferences) {
  TriangleMesh m;
  ASSERT_EQ(load_mesh(data_dir() + "/cube.obj", m), "");
  EXPECT_EQ(m.vertices.size(), 8u);
  expect_unit_cube(m);
}

TEST(MeshIo, ObjNegativeIndicesCrlfAndUppercaseExtension) {
  const std::string text = "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf -3 -2 -1\r\n";
  TriangleMesh m;
  ASSERT_EQ(load_mesh(write_file("TRI.OBJ", text), m), "");
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0][0], 0u);
  EXPECT_EQ(m.triangles[0][2], 2u);
}

TEST(MeshIo, AsciiStlSeveralSolidsAndMissingEndsolid) {
  const std::string facet =
      "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 endloop endfacet\n";
  TriangleMesh m;
  EXPECT_EQ(parse_stl("solid a\n" + facet + "endsolid a\nsolid b\n" + facet + facet, "x", m), "");
  EXPECT_EQ(m.triangles.size(), 3u);
}

TEST(MeshIo, MissingFileNamesTheFile) {
  TriangleMesh m;
  const std::string path = data_dir() + "/does_not_exist.stl";
  const std::string err = load_mesh(path, m);
  EXPECT_NE(err.find(path), std::string::npos) << err;
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
  EXPECT_TRUE(m.triangles.empty());
}

TEST(MeshIo, EmptyFile) {
  for (const char* name : {"empty.stl", "empty.obj"}) {
    TriangleMesh m;
    const std::string path = write_file(name, "");
    const std::string err = load_mesh(path, m);
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_NE(err.find("is empty"), std::string::npos) << err;
  }
}

TEST(MeshIo, GarbageFiles) {
  std::mt19937 rng(12345);
  std::string junk(3000, '\0');
  for (char& c : junk) c = static_cast<char>(rng() & 0xff);
  for (const char* name : {"garbage.stl", "garbage.obj"}) {
    TriangleMesh m;
    const std::string path = write_file(name, junk);
    const std::string err = load_mesh(path, m);
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_NE(err.find("malformed"), std::string::npos) << err;
    EXPECT_TRUE(m.triangles.empty() && m.vertices.empty());
  }
  // Text that starts like ASCII STL but goes wrong names the line.
  TriangleMesh m;
  const std::string err =
      parse_stl("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
                "bad.stl", m);
  EXPECT_NE(err.find("bad.stl"), std::string::npos) << err;
  EXPECT_NE(err.find("line 6"), std::string::npos) << err;
  EXPECT_NE(err.find("'vertex'"), std::string::npos) << err;
}

TEST(MeshIo, OtherErrors) {
  TriangleMesh m;
  EXPECT_NE(load_mesh(data_dir() + "/cube.ply", m).find("unsupported format"), std::string::npos);
  EXPECT_NE(load_mesh(data_dir(), m).find("unsupported format"), std::string::npos);
  const std::string dir_path = (scratch_dir() / "folder.stl").string();
  std::filesystem::create_directories(dir_path);
  EXPECT_NE(load_mesh(dir_path, m).find("directory"), std::string::npos);
  EXPECT_NE(parse_obj("v 0 0 0\nv 1 0 0\nf 1 2 3\n", "o", m).find("only 2 vertices"),
            std::string::npos);
  EXPECT_NE(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "o", m).find("at least 3"),
            std::string::npos);
  EXPECT_NE(parse_obj("v 0 0 nan\n", "o", m).find("line 1"), std::string::npos);
  EXPECT_NE(parse_obj("v 0 0 0\n", "o", m).find("no faces"), std::string::npos);
  EXPECT_NE(parse_obj("v 0 0 0\nf 0 1 1\n", "o", m).find("bad face"), std::string::npos);
  EXPECT_NE(parse_stl("solid x\nendsolid x\n", "s", m).find("no triangles"), std::string::npos);
  std::string header_only(84, '\0');
  EXPECT_NE(parse_stl(header_only, "s", m).find("no triangles"), std::string::npos);
  EXPECT_TRUE(m.triangles.empty());
}

// Every truncation of a valid file and random mutations of it are rejected or parsed, never
// crash (run under the sanitizer configuration this also checks memory safety).
TEST(MeshIo, TruncatedAndMutatedInputsNeverCrash) {
  const std::string bin = read_file(data_dir() + "/cube_binary.stl");
  const std::string asc = read_file(data_dir() + "/tetra_ascii.stl");
  const std::string obj = read_file(data_dir() + "/cube.obj");
  ASSERT_EQ(bin.size(), 84u + 50u * 12u);
  TriangleMesh m;
  for (std::size_t n = 0; n < bin.size(); ++n) {
    EXPECT_FALSE(parse_stl(std::string_view(bin).substr(0, n), "t", m).empty()) << n;
  }
  for (std::size_t n = 0; n < asc.size(); ++n)
    (void)parse_stl(std::string_view(asc).substr(0, n), "t", m);
  for (std::size_t n = 0; n < obj.size(); ++n)
    (void)parse_obj(std::string_view(obj).substr(0, n), "t", m);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    for (const std::string* src : {&bin, &asc, &obj}) {
      std::string s = *src;
      for (int k = 0; k < 5; ++k) s[rng() % s.size()] = static_cast<char>(rng() & 0xff);
      const std::string e1 = parse_stl(s, "m", m);
      if (e1.empty()) {
        EXPECT_FALSE(m.triangles.empty());
      }
      const std::string e2 = parse_obj(s, "m", m);
      if (e2.empty()) {
        EXPECT_FALSE(m.triangles.empty());
      }
    }
  }
}

}  // namespace

// Gmsh MSH input and output (dem/src/gmsh_io.cpp): round trips of generated walls, hand-written MSH 4.1
// and 2.2 files, the errors, and read_wall_surface's choice of reader.
#include "mesh_file_test.hpp"

#include "silo/dem/surface_triangulation.hpp"
#include "silo/geometry/silo_geometry.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using silo::dem::SurfaceTriangulation;
using silo::geometry::SiloGeometry;
using Triangles = std::vector<std::array<std::uint32_t, 3>>;

class GmshFiles : public silo::testing::MeshFileTest {};

/// Equal bit for bit (so -0.0 differs from 0.0).
bool same_bits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

void expect_identical(const SurfaceTriangulation& expected, const SurfaceTriangulation& read) {
  ASSERT_EQ(read.vertices.size(), expected.vertices.size());
  for (std::size_t v = 0; v < expected.vertices.size(); ++v) {
    ASSERT_TRUE(same_bits(read.vertices[v], expected.vertices[v]))
        << "vertex " << v << ": " << read.vertices[v].transpose() << " instead of "
        << expected.vertices[v].transpose();
  }
  EXPECT_EQ(read.triangles, expected.triangles);
  EXPECT_EQ(read.region, expected.region);
  EXPECT_EQ(read.region_names, expected.region_names);
}

/// Expects read_gmsh(file) to throw a std::runtime_error whose message holds every one of `parts`.
void expect_gmsh_error(const std::string& file, std::initializer_list<std::string> parts) {
  try {
    (void)silo::dem::read_gmsh(file);
    ADD_FAILURE() << "read " << file << " without error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message: '" << message << "', expected '" << part << "'";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Round trips
// ---------------------------------------------------------------------------------------------

TEST_F(GmshFiles, RoundTripOfTheWallMeshIsBitwise) {
  for (const double d : {0.040, 0.060}) {
    SiloGeometry g;
    g.orifice_diameter_m = d;
    const SurfaceTriangulation mesh = silo::geometry::generate_wall_mesh(g, {64, 0.0});
    ASSERT_EQ(mesh.region_names, (std::vector<std::string>{"barrel", "hopper"}));
    silo::dem::write_gmsh(mesh, path("wall.msh"));
    expect_identical(mesh, silo::dem::read_gmsh(path("wall.msh")));
  }
}

TEST_F(GmshFiles, WrittenFileIsMsh41WithOnePhysicalSurfacePerRegion) {
  SiloGeometry g;
  const SurfaceTriangulation mesh = silo::geometry::generate_wall_mesh(g, {8, 0.0});
  silo::dem::write_gmsh(mesh, path("wall.msh"));
  const std::string text = silo::testing::read_file_bytes(path("wall.msh"));
  EXPECT_EQ(text.rfind("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", 0), 0u);
  EXPECT_NE(text.find("$PhysicalNames\n2\n2 1 \"barrel\"\n2 2 \"hopper\"\n$EndPhysicalNames\n"),
            std::string::npos);
  EXPECT_NE(text.find("$Entities\n0 0 2 0\n"), std::string::npos);
  // Node and element tags 1 .. n.
  std::ostringstream nodes_header;
  nodes_header << "$Nodes\n2 " << mesh.vertices.size() << " 1 " << mesh.vertices.size() << '\n';
  EXPECT_NE(text.find(nodes_header.str()), std::string::npos);
  std::ostringstream elements_header;
  elements_header << "$Elements\n2 " << mesh.triangles.size() << " 1 " << mesh.triangles.size() << '\n';
  EXPECT_NE(text.find(elements_header.str()), std::string::npos);
}

TEST_F(GmshFiles, RoundTripKeepsInterleavedRegionsAndAwkwardCoordinates) {
  SurfaceTriangulation s;
  s.vertices = {{1.0 / 3.0, 0.1, -0.0},
                {2.0 / 3.0, 1e-7, 0.0},
                {-0.7, 1.0 / 7.0, 5e-3},
                {0.30000000000000004, 0.2, 0.3},
                {1e5 / 3.0, 0.0, 0.0}};
  s.triangles = {{0, 1, 2}, {1, 3, 2}, {2, 3, 4}, {0, 4, 3}};
  s.region = {1, 0, 1, 2};  // regions interleaved along the triangle order; region 2 unnamed
  s.region_names = {"outer wall", "b", "c"};
  silo::dem::write_gmsh(s, path("small.msh"));
  expect_identical(s, silo::dem::read_gmsh(path("small.msh")));

  // A region without a name is written as an unnamed physical group and reads back as
  // "physical_<tag>"; a named region without triangles survives.
  SurfaceTriangulation unnamed = s;
  unnamed.region = {0, 0, 0, 2};
  unnamed.region_names = {"", "empty", "last"};
  silo::dem::write_gmsh(unnamed, path("unnamed.msh"));
  const SurfaceTriangulation read = silo::dem::read_gmsh(path("unnamed.msh"));
  EXPECT_EQ(read.region, unnamed.region);
  EXPECT_EQ(read.region_names, (std::vector<std::string>{"physical_1", "empty", "last"}));
}

TEST_F(GmshFiles, UntaggedSurfaceRoundTripsUntagged) {
  SiloGeometry g;
  const SurfaceTriangulation gate = silo::geometry::generate_gate_mesh(g, -0.001);
  ASSERT_TRUE(gate.region.empty());
  silo::dem::write_gmsh(gate, path("gate.msh"));
  EXPECT_EQ(silo::testing::read_file_bytes(path("gate.msh")).find("$PhysicalNames"), std::string::npos);
  const SurfaceTriangulation read = silo::dem::read_gmsh(path("gate.msh"));
  expect_identical(gate, read);
  EXPECT_TRUE(read.region_names.empty());
}

TEST_F(GmshFiles, WriteRejectsInconsistentSurfaces) {
  SurfaceTriangulation s;
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.triangles = {{0, 1, 2}};
  s.region = {1};
  s.region_names = {"only"};  // tag 1 has no name
  EXPECT_THROW(silo::dem::write_gmsh(s, path("a.msh")), std::invalid_argument);
  s.region = {0, 0};  // two tags for one triangle
  EXPECT_THROW(silo::dem::write_gmsh(s, path("b.msh")), std::invalid_argument);
  s.region = {0};
  s.region_names = {"say \"cheese\""};
  EXPECT_THROW(silo::dem::write_gmsh(s, path("c.msh")), std::invalid_argument);
  s.region_names = {"fine"};
  s.triangles = {{0, 1, 3}};
  EXPECT_THROW(silo::dem::write_gmsh(s, path("d.msh")), std::invalid_argument);
  s.triangles = {{0, 1, 2}};
  EXPECT_THROW(silo::dem::write_gmsh(s, path("no_such_dir/e.msh")), std::runtime_error);
  EXPECT_NO_THROW(silo::dem::write_gmsh(s, path("f.msh")));
}

// ---------------------------------------------------------------------------------------------
// Hand-written files
// ---------------------------------------------------------------------------------------------

// Nodes (mm) with sparse tags 3, 7, 12, 40, 41, 100; triangles 1, 2 in "barrel", 3 in "hopper".
const Eigen::Vector3d node3(0, 0, 0), node7(12.5, 0, 0), node12(12.5, 25, 0), node40(0, 25, 0),
    node41(12.5, 0, -8), node100(0, 0, -8);

const std::string msh41 =
    "$MeshFormat\n"  // line 1
    "4.1 0 8\n"
    "$EndMeshFormat\n"
    "$PhysicalNames\n"
    "3\n"  // line 5
    "1 5 \"rim\"\n"
    "2 1 \"barrel\"\n"
    "2 2 \"hopper\"\n"
    "$EndPhysicalNames\n"
    "$Entities\n"  // line 10
    "1 1 2 0\n"
    "1 0 0 0 0\n"
    "1 0 0 0 12.5 0 0 1 5 2 1 -1\n"
    "10 0 0 0 12.5 25 0 1 1 0\n"
    "20 0 0 -8 12.5 0 0 1 2 0\n"  // line 15
    "$EndEntities\n"
    "$Nodes\n"
    "3 6 3 100\n"
    "0 1 0 1\n"
    "3\n"  // line 20
    "0 0 0\n"
    "2 10 1 3\n"  // a parametric block: x y z u v
    "7\n"
    "12\n"
    "40\n"  // line 25
    "12.5 0 0 0.5 0\n"
    "12.5 25 0 0.5 1\n"
    "0 25 0 0 1\n"
    "2 20 0 2\n"
    "100\n"  // line 30
    "41\n"
    "0 0 -8\n"
    "12.5 0 -8\n"
    "$EndNodes\n"
    "$Elements\n"  // line 35
    "4 5 1 60\n"
    "2 20 2 1\n"  // the hopper block first: triangles come back in element tag order
    "3 3 41 100\n"
    "0 1 15 1\n"
    "50 3\n"  // line 40
    "1 1 1 1\n"
    "51 3 7\n"
    "2 10 2 2\n"
    "1 3 7 12\n"
    "2 3 12 40\n"  // line 45
    "$EndElements\n";

const std::string msh22 =
    "$MeshFormat\n"  // line 1
    "2.2 0 8\n"
    "$EndMeshFormat\n"
    "$Comments\n"
    "an unknown section $Nodes 1 2 3\n"  // line 5
    "$EndComments\n"
    "$PhysicalNames\n"
    "2\n"
    "2 20 \"barrel\"\n"
    "2 10 \"hopper\"\n"  // line 10
    "$EndPhysicalNames\n"
    "$Nodes\n"
    "6\n"
    "100 0 0 -8\n"
    "3 0 0 0\n"  // line 15
    "7 12.5 0 0\n"
    "12 12.5 25 0\n"
    "40 0 25 0\n"
    "41 12.5 0 -8\n"
    "$EndNodes\n"  // line 20
    "$Elements\n"
    "5\n"
    "1 15 2 0 1 3\n"
    "2 1 2 0 1 3 7\n"
    "5 2 2 20 1 3 7 12\n"  // line 25
    "6 2 2 20 1 3 12 40\n"
    "9 2 2 10 2 3 41 100\n"
    "$EndElements\n";

TEST_F(GmshFiles, ReadsMsh41WithEntitiesSparseTagsAndSkippedElements) {
  const SurfaceTriangulation s = silo::dem::read_gmsh(write_text("hand41.msh", msh41), 0.001);
  // Vertices in node tag order: 3, 7, 12, 40, 41, 100.
  ASSERT_EQ(s.vertices.size(), 6u);
  const double mm = 0.001;
  EXPECT_EQ(s.vertices[0], mm * node3);
  EXPECT_EQ(s.vertices[1], mm * node7);
  EXPECT_EQ(s.vertices[2], mm * node12);
  EXPECT_EQ(s.vertices[3], mm * node40);
  EXPECT_EQ(s.vertices[4], mm * node41);
  EXPECT_EQ(s.vertices[5], mm * node100);
  EXPECT_EQ(s.triangles, (Triangles{{0, 1, 2}, {0, 2, 3}, {0, 4, 5}}));
  EXPECT_EQ(s.region_names, (std::vector<std::string>{"barrel", "hopper"}));  // the 1-D "rim" is no region
  EXPECT_EQ(s.region, (std::vector<int>{0, 0, 1}));
}

TEST_F(GmshFiles, ReadsMsh22WithRegionsInPhysicalTagOrder) {
  const SurfaceTriangulation s = silo::dem::read_gmsh(write_text("hand22.msh", msh22), 0.001);
  ASSERT_EQ(s.vertices.size(), 6u);
  const double mm = 0.001;
  EXPECT_EQ(s.vertices[0], mm * node3);
  EXPECT_EQ(s.vertices[3], mm * node40);
  EXPECT_EQ(s.vertices[5], mm * node100);
  EXPECT_EQ(s.triangles, (Triangles{{0, 1, 2}, {0, 2, 3}, {0, 4, 5}}));
  // Physical tag 10 ("hopper") comes before 20 ("barrel").
  EXPECT_EQ(s.region_names, (std::vector<std::string>{"hopper", "barrel"}));
  EXPECT_EQ(s.region, (std::vector<int>{1, 1, 0}));
}

TEST_F(GmshFiles, UnnamedGroupsUntaggedFilesAndDegenerateTriangles) {
  const std::string head =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";
  // Physical 4 has no name; element 2 repeats a node (dropped, and the regions stay in step).
  SurfaceTriangulation s = silo::dem::read_gmsh(
      write_text("unnamed.msh",
                 head + "$Elements\n3\n1 2 2 4 1 1 2 3\n2 2 2 4 1 1 1 4\n3 2 2 8 1 1 3 4\n$EndElements\n"));
  EXPECT_EQ(s.triangles, (Triangles{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(s.region, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.region_names, (std::vector<std::string>{"physical_4", "physical_8"}));
  // No physical groups (tag 0, or no tags at all): untagged.
  s = silo::dem::read_gmsh(
      write_text("untagged.msh", head + "$Elements\n2\n1 2 2 0 1 1 2 3\n2 2 0 1 3 4\n$EndElements\n"));
  EXPECT_EQ(s.triangles.size(), 2u);
  EXPECT_TRUE(s.region.empty());
  EXPECT_TRUE(s.region_names.empty());
}

// ---------------------------------------------------------------------------------------------
// Errors: "PATH:LINE: message"
// ---------------------------------------------------------------------------------------------

/// `text` with the first occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(GmshFiles, BinaryAndUnsupportedVersionsAreRejected) {
  std::string binary = "$MeshFormat\n4.1 1 8\n";
  binary += std::string("\x01\x00\x00\x00\n", 5);
  binary += "$EndMeshFormat\n";
  std::string file = write_text("binary.msh", binary);
  expect_gmsh_error(file, {file + ":2:", "binary MSH is not supported; save as ASCII (Mesh.Binary = 0)"});
  file = write_text("v40.msh", replaced(msh41, "4.1 0 8", "4 0 8"));
  expect_gmsh_error(file, {file + ":2:", "version 4", "4.1 or 2.2"});
  file = write_text("not_msh.msh", "hello\n");
  expect_gmsh_error(file, {file + ":1:", "$MeshFormat"});
  file = write_text("empty.msh", "");
  expect_gmsh_error(file, {file});
}

TEST_F(GmshFiles, UnsupportedElementTypesNameTheLine) {
  // MSH 4.1: the type is on the block header (line 43); a quadrangle block.
  std::string file =
      write_text("quad41.msh", replaced(replaced(msh41, "2 10 2 2\n", "2 10 3 2\n"), "1 3 7 12\n2 3 12 40\n",
                                        "1 3 7 12 40\n2 3 12 40 7\n"));
  expect_gmsh_error(file, {file + ":43:", "element type 3 (4-node quadrangle)", "3-node triangles"});
  // MSH 2.2: a 6-node triangle on line 26, a tetrahedron on line 27.
  file = write_text("tri6.msh", replaced(msh22, "6 2 2 20 1 3 12 40\n", "6 9 2 20 1 3 12 40 7 41 100\n"));
  expect_gmsh_error(file, {file + ":26:", "element type 9 (6-node triangle)"});
  file = write_text("tet.msh", replaced(msh22, "9 2 2 10 2 3 41 100\n", "9 4 2 10 2 3 41 100 7\n"));
  expect_gmsh_error(file, {file + ":27:", "element type 4"});
}

TEST_F(GmshFiles, MissingEndAndTruncatedFilesAreErrors) {
  // $EndNodes missing: $Elements comes where it belongs (line 20).
  std::string file = write_text("no_end_nodes.msh", replaced(msh22, "$EndNodes\n", ""));
  expect_gmsh_error(file, {file + ":20:", "expected $EndNodes", "$Elements"});
  // Cut off inside $Nodes (after line 16).
  file = write_text("cut.msh", msh22.substr(0, msh22.find("12 12.5 25 0\n")));
  expect_gmsh_error(file, {file + ":16:", "end of file", "$EndNodes"});
  // A $Nodes section shorter than its header says (4.1: the third block is missing a coordinate line).
  file = write_text("short41.msh", replaced(msh41, "12.5 0 -8\n", ""));
  expect_gmsh_error(file, {file + ":33:", "$Nodes"});
  // No $EndElements at the end of the file.
  file = write_text("no_end_elements.msh", replaced(msh41, "$EndElements\n", ""));
  expect_gmsh_error(file, {file + ":", "$EndElements"});
  // An unknown section that never ends.
  file = write_text("no_end_comments.msh", replaced(msh22, "$EndComments\n", ""));
  expect_gmsh_error(file, {file + ":", "$EndComments", "opened at line 4"});
  // No $Elements at all.
  file = write_text("no_elements.msh", msh22.substr(0, msh22.find("$Elements")));
  expect_gmsh_error(file, {file + ":", "$Elements"});
}

TEST_F(GmshFiles, UndefinedNodesAndMalformedRecordsNameTheLine) {
  // Element 6 (line 26) refers to node 99.
  std::string file =
      write_text("undefined.msh", replaced(msh22, "6 2 2 20 1 3 12 40\n", "6 2 2 20 1 3 12 99\n"));
  expect_gmsh_error(file, {file + ":26:", "node 99", "$Nodes does not define"});
  // 4.1: element 2 (line 45) refers to node 4, which is not defined (tags are sparse).
  file = write_text("undefined41.msh", replaced(msh41, "2 3 12 40\n", "2 3 12 4\n"));
  expect_gmsh_error(file, {file + ":45:", "node 4"});
  // A node defined twice (lines 15 and 16).
  file = write_text("twice.msh", replaced(msh22, "7 12.5 0 0\n", "3 12.5 0 0\n"));
  expect_gmsh_error(file, {file + ":16:", "node tag 3", "twice", "line 15"});
  // A coordinate that is not a number (line 17), a node line with two coordinates (line 18).
  file = write_text("nan.msh", replaced(msh22, "12 12.5 25 0\n", "12 12.5 2x5 0\n"));
  expect_gmsh_error(file, {file + ":17:", "'2x5'"});
  file = write_text("short_node.msh", replaced(msh22, "40 0 25 0\n", "40 0 25\n"));
  expect_gmsh_error(file, {file + ":18:", "x y z"});
  // A triangle with a missing node (line 25).
  file = write_text("short_triangle.msh", replaced(msh22, "5 2 2 20 1 3 7 12\n", "5 2 2 20 1 3 7\n"));
  expect_gmsh_error(file, {file + ":25:", "triangle"});
  // 4.1: a triangle block on a surface entity missing from $Entities (line 43).
  file = write_text("no_entity.msh", replaced(msh41, "2 10 2 2\n", "2 11 2 2\n"));
  expect_gmsh_error(file, {file + ":43:", "surface entity 11", "$Entities"});
}

TEST_F(GmshFiles, TrianglesMixedWithAndWithoutPhysicalGroupAreAnError) {
  // MSH 2.2: triangle 6 (line 26) has physical tag 0.
  std::string file =
      write_text("mixed22.msh", replaced(msh22, "6 2 2 20 1 3 12 40\n", "6 2 2 0 1 3 12 40\n"));
  expect_gmsh_error(file, {file + ":26:", "no physical group", "line 25"});
  // MSH 4.1: surface entity 10 (lines 44, 45) has no physical tag, entity 20 has.
  file = write_text("mixed41.msh", replaced(msh41, "10 0 0 0 12.5 25 0 1 1 0\n", "10 0 0 0 12.5 25 0 0 0\n"));
  expect_gmsh_error(file, {file + ":44:", "no physical group", "line 38"});
}

// ---------------------------------------------------------------------------------------------
// read_wall_surface
// ---------------------------------------------------------------------------------------------

TEST_F(GmshFiles, ReadWallSurfaceChoosesTheReaderByExtension) {
  SiloGeometry g;
  const SurfaceTriangulation mesh = silo::geometry::generate_wall_mesh(g, {16, 0.0});
  SurfaceTriangulation in_mm = mesh;
  for (auto& v : in_mm.vertices) v *= 1000.0;
  silo::dem::write_gmsh(in_mm, path("wall.msh"));
  silo::dem::write_gmsh(in_mm, path("WALL.MSH"));
  silo::dem::write_stl(in_mm, path("wall.STL"));
  silo::dem::write_stl(in_mm, path("wall.stl"));

  for (const std::string name : {"wall.msh", "WALL.MSH"}) {
    const SurfaceTriangulation read = silo::dem::read_wall_surface(path(name), 0.001);
    EXPECT_EQ(read.triangles, mesh.triangles) << name;
    EXPECT_EQ(read.region, mesh.region) << name;  // only the Gmsh file carries the regions
    EXPECT_EQ(read.region_names, mesh.region_names) << name;
    ASSERT_EQ(read.vertices.size(), mesh.vertices.size()) << name;
    EXPECT_EQ(read.vertices[1], 0.001 * in_mm.vertices[1]) << name;  // length_scale applied
  }
  for (const std::string name : {"wall.stl", "wall.STL"}) {
    const SurfaceTriangulation read = silo::dem::read_wall_surface(path(name), 0.001);
    EXPECT_EQ(read.triangles.size(), mesh.triangles.size()) << name;
    EXPECT_TRUE(read.region.empty()) << name;
    EXPECT_NEAR((read.vertices[read.triangles[0][0]] - mesh.vertices[mesh.triangles[0][0]]).norm(), 0.0,
                1e-7);
  }

  for (const std::string name : {"wall.obj", "wall", "wall.msh.gz"}) {
    const std::string file = write_text(name, "solid x\nendsolid x\n");
    try {
      (void)silo::dem::read_wall_surface(file);
      ADD_FAILURE() << "read " << file << " without error";
    } catch (const std::runtime_error& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(file), std::string::npos) << message;
      EXPECT_NE(message.find(".stl"), std::string::npos) << message;
      EXPECT_NE(message.find(".msh"), std::string::npos) << message;
    }
  }
}

}  // namespace

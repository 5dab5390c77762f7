// STL input and output (dem/src/stl_io.cpp) on generated silo walls and on hand-written files.
#include "mesh_file_test.hpp"

#include "silo/dem/surface_triangulation.hpp"
#include "silo/geometry/silo_geometry.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using silo::dem::SurfaceTriangulation;
using silo::geometry::SiloGeometry;

class StlFiles : public silo::testing::MeshFileTest {};

/// Expects `read` to hold the triangles of `original` in the same order and orientation, with
/// corners equal to float precision, and shared vertices still shared: the map from original to read
/// vertex indices must be one-to-one.
void expect_same_surface(const SurfaceTriangulation& original, const SurfaceTriangulation& read,
                         double scale_m) {
  ASSERT_EQ(read.triangles.size(), original.triangles.size());
  EXPECT_EQ(read.vertices.size(), original.vertices.size());
  std::map<std::uint32_t, std::uint32_t> original_to_read;
  std::map<std::uint32_t, std::uint32_t> read_to_original;
  const double float_precision = 2.0 * static_cast<double>(std::numeric_limits<float>::epsilon()) * scale_m;
  for (std::size_t t = 0; t < original.triangles.size(); ++t) {
    for (std::size_t c = 0; c < 3; ++c) {
      const std::uint32_t o = original.triangles[t][c];
      const std::uint32_t r = read.triangles[t][c];
      ASSERT_LT((read.vertices[r] - original.vertices[o]).norm(), float_precision)
          << "triangle " << t << " corner " << c;
      const auto [it, inserted] = original_to_read.emplace(o, r);
      EXPECT_EQ(it->second, r) << "original vertex " << o << " split on reading";
      const auto [back, back_inserted] = read_to_original.emplace(r, o);
      EXPECT_EQ(back->second, o) << "read vertex " << r << " merges distinct vertices";
      (void)inserted;
      (void)back_inserted;
    }
  }
}

TEST_F(StlFiles, BinaryRoundTripOfTheWallMesh) {
  for (const double d : {0.040, 0.060}) {
    SiloGeometry g;
    g.orifice_diameter_m = d;
    const SurfaceTriangulation mesh = silo::geometry::generate_wall_mesh(g, {64, 0.0});
    silo::dem::write_stl(mesh, path("wall.stl"));
    const SurfaceTriangulation read = silo::dem::read_stl(path("wall.stl"));
    expect_same_surface(mesh, read, g.top_z_m());
    EXPECT_TRUE(read.region.empty());  // binary STL carries no region tags
    EXPECT_TRUE(read.region_names.empty());
  }
}

TEST_F(StlFiles, BinaryLayoutIsFloat32LittleEndianWithUnitNormals) {
  SurfaceTriangulation square;
  square.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  silo::dem::write_stl(square, path("square.stl"), "test header");
  const std::string file_bytes = silo::testing::read_file_bytes(path("square.stl"));
  const std::vector<unsigned char> bytes(file_bytes.begin(), file_bytes.end());
  ASSERT_EQ(bytes.size(), 84u + 50u * 2u);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 11), "test header");
  EXPECT_EQ(bytes[80] | bytes[81] << 8 | bytes[82] << 16 | bytes[83] << 24, 2);
  auto float_at = [&](std::size_t offset) {
    const std::uint32_t bits = std::uint32_t{bytes[offset]} | std::uint32_t{bytes[offset + 1]} << 8 |
                               std::uint32_t{bytes[offset + 2]} << 16 |
                               std::uint32_t{bytes[offset + 3]} << 24;
    float value = 0;
    std::memcpy(&value, &bits, 4);
    return value;
  };
  // Second facet: normal (0, 0, 1), then corners 0, 2, 3, then two zero attribute bytes.
  const std::size_t facet = 84 + 50;
  EXPECT_EQ(float_at(facet + 0), 0.0f);
  EXPECT_EQ(float_at(facet + 4), 0.0f);
  EXPECT_EQ(float_at(facet + 8), 1.0f);
  EXPECT_EQ(float_at(facet + 12 + 12 + 0), 2.0f);  // corner 2: (2, 2, 0)
  EXPECT_EQ(float_at(facet + 12 + 12 + 4), 2.0f);
  EXPECT_EQ(float_at(facet + 12 + 24 + 4), 2.0f);  // corner 3: (0, 2, 0)
  EXPECT_EQ(bytes[facet + 48], 0);
  EXPECT_EQ(bytes[facet + 49], 0);
}

TEST_F(StlFiles, LengthScaleConvertsMillimetres) {
  SiloGeometry g;
  const SurfaceTriangulation mesh = silo::geometry::generate_wall_mesh(g, {24, 0.0});
  SurfaceTriangulation in_mm = mesh;
  for (auto& v : in_mm.vertices) v *= 1000.0;
  silo::dem::write_stl(in_mm, path("wall_mm.stl"));
  // The default tolerance (1e-9 m) applies after scaling; the mesh's spacing is millimetres.
  expect_same_surface(mesh, silo::dem::read_stl(path("wall_mm.stl"), 0.001), g.top_z_m());
}

TEST_F(StlFiles, AsciiFileIsReadMergedAndKeepsItsOrientation) {
  // A unit square in two triangles whose corners repeat as text; the second facet's stored normal is
  // wrong on purpose (the vertex order defines the orientation); a third facet is degenerate (two
  // equal corners) and must be dropped. Mixed case keywords, CRLF line ends, blank lines.
  const std::string text =
      "solid square\r\n"
      "  facet normal 0 0 1\r\n"
      "    outer loop\r\n"
      "      vertex 0 0 0\r\n"
      "      vertex 1 0 0\r\n"
      "      vertex 1 1 0\r\n"
      "    endloop\r\n"
      "  endfacet\r\n"
      "\r\n"
      "  FACET NORMAL 0 0 -1\r\n"
      "    OUTER LOOP\r\n"
      "      VERTEX 0.0 0.0 0.0\r\n"
      "      VERTEX 1e0 +1.0 0\r\n"
      "      VERTEX 0 1 0\r\n"
      "    ENDLOOP\r\n"
      "  ENDFACET\r\n"
      "  facet normal 0 0 1\r\n"
      "    outer loop\r\n"
      "      vertex 0 0 0\r\n"
      "      vertex 1 0 0\r\n"
      "      vertex 1 0 0\r\n"
      "    endloop\r\n"
      "  endfacet\r\n"
      "endsolid square\r\n";
  const SurfaceTriangulation s = silo::dem::read_stl(write_text("square.stl", text), 2.0);
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_EQ(s.vertices.size(), 4u);
  double area = 0.0;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d n =
        (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]);
    EXPECT_GT(n.z(), 0.0) << "orientation not kept";
    area += 0.5 * n.norm();
  }
  EXPECT_DOUBLE_EQ(area, 4.0);  // length_scale 2: a 2 x 2 square
  // The diagonal is shared by both triangles.
  EXPECT_EQ(s.triangles[0][0], s.triangles[1][0]);
  EXPECT_EQ(s.triangles[0][2], s.triangles[1][1]);
}

TEST_F(StlFiles, MergeToleranceAcrossHashCells) {
  // Two triangles meeting at corners that differ by 3e-10 m, on either side of x = 0 (and so in
  // different cells of a grid of 1e-9 m cells): merged with the default tolerance, kept apart with
  // a tighter one.
  const std::string text =
      "solid pair\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex -3e-10 1e-10 0\nvertex 0 -1 0\nvertex 1 0 "
      "0\nendloop\nendfacet\n"
      "endsolid pair\n";
  const std::string file = write_text("pair.stl", text);
  EXPECT_EQ(silo::dem::read_stl(file).vertices.size(), 4u);
  EXPECT_EQ(silo::dem::read_stl(file, 1.0, 1e-12).vertices.size(), 5u);
  EXPECT_EQ(silo::dem::read_stl(file, 1.0, 0.0).vertices.size(), 5u);
}

TEST_F(StlFiles, DegenerateBinaryTrianglesAreDropped) {
  SurfaceTriangulation s;
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {0, 0, 1}};
  s.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 4}};  // the middle one is collinear: zero area
  silo::dem::write_stl(s, path("degenerate.stl"));
  const SurfaceTriangulation read = silo::dem::read_stl(path("degenerate.stl"));
  ASSERT_EQ(read.triangles.size(), 2u);
  EXPECT_EQ(read.vertices.size(), 4u);  // vertex (2, 0, 0) was used only by the dropped triangle
  const auto& second = read.triangles[1];
  EXPECT_EQ(read.vertices[second[0]], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(read.vertices[second[1]], Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(read.vertices[second[2]], Eigen::Vector3d(0, 0, 1));
}

/// One ASCII facet (normal left zero: the vertex order rules).
std::string ascii_facet(const std::string& a, const std::string& b, const std::string& c) {
  return "  facet normal 0 0 0\n    outer loop\n      vertex " + a + "\n      vertex " + b +
         "\n      vertex " + c + "\n    endloop\n  endfacet\n";
}

TEST_F(StlFiles, AsciiSolidsAreNamedRegions) {
  // Three solids: "barrel" (two facets), "hopper" (a good facet and a degenerate one, dropped), then
  // "barrel" again (shares the first region). The solids share corners, which are welded across them.
  const std::string text = "solid barrel\n" + ascii_facet("0 0 1", "1 0 1", "1 1 1") +
                           ascii_facet("0 0 1", "1 1 1", "0 1 1") + "endsolid barrel\n" + "solid hopper\n" +
                           ascii_facet("0 0 0", "1 0 0", "1 0 0") + ascii_facet("0 0 0", "1 0 1", "0 0 1") +
                           "endsolid hopper\n" + "SOLID barrel\n" + ascii_facet("0 1 1", "1 1 1", "1 1 2") +
                           "endsolid\n";
  const SurfaceTriangulation s = silo::dem::read_stl(write_text("regions.stl", text), 0.5);
  ASSERT_EQ(s.triangles.size(), 4u);
  ASSERT_EQ(s.region.size(), 4u);
  EXPECT_EQ(s.region_names, (std::vector<std::string>{"barrel", "hopper"}));
  EXPECT_EQ(s.region, (std::vector<int>{0, 0, 1, 0}));
  // The hopper facet (the degenerate one before it dropped) kept its corners, scaled by 0.5.
  EXPECT_EQ(s.vertices[s.triangles[2][1]], Eigen::Vector3d(0.5, 0, 0.5));
  EXPECT_EQ(s.vertices[s.triangles[2][2]], Eigen::Vector3d(0, 0, 0.5));
  // Corner (0 0 1) is shared by the barrel and hopper facets; (1 1 2) only by the last one.
  EXPECT_EQ(s.triangles[0][0], s.triangles[2][2]);
  EXPECT_EQ(s.vertices.size(), 6u);  // (1 0 0) was only in the dropped facet
}

TEST_F(StlFiles, NamelessAsciiSolidsAreUntagged) {
  // One unnamed solid: untagged.
  const std::string one = "solid\n" + ascii_facet("0 0 0", "1 0 0", "0 1 0") + "endsolid\n";
  SurfaceTriangulation s = silo::dem::read_stl(write_text("one.stl", one));
  EXPECT_EQ(s.triangles.size(), 1u);
  EXPECT_TRUE(s.region.empty());
  EXPECT_TRUE(s.region_names.empty());
  // Two unnamed solids: still untagged, one surface.
  s = silo::dem::read_stl(write_text("two.stl", one + one));
  EXPECT_EQ(s.triangles.size(), 2u);
  EXPECT_TRUE(s.region.empty());
  EXPECT_TRUE(s.region_names.empty());
  // A single named solid is an exporter's label, not a region: untagged.
  const std::string named =
      "solid  my   wall\n" + ascii_facet("0 0 0", "1 0 0", "0 1 0") + "endsolid my wall\n";
  s = silo::dem::read_stl(write_text("named.stl", named));
  EXPECT_TRUE(s.region.empty());
  EXPECT_TRUE(s.region_names.empty());
  // Two solids of that one name: still one label, untagged.
  s = silo::dem::read_stl(write_text("named_twice.stl", named + named));
  EXPECT_EQ(s.triangles.size(), 2u);
  EXPECT_TRUE(s.region.empty());
  // Beside another solid it is a region; several words are joined by single spaces.
  s = silo::dem::read_stl(
      write_text("named_and_gate.stl",
                 named + "solid gate\n" + ascii_facet("0 0 1", "1 0 1", "0 1 1") + "endsolid gate\n"));
  EXPECT_EQ(s.region_names, (std::vector<std::string>{"my wall", "gate"}));
  EXPECT_EQ(s.region, (std::vector<int>{0, 1}));
  // An unnamed solid among named ones is the region "".
  s = silo::dem::read_stl(write_text(
      "mixed.stl", one + "solid gate\n" + ascii_facet("0 0 1", "1 0 1", "0 1 1") + "endsolid gate\n"));
  EXPECT_EQ(s.region_names, (std::vector<std::string>{"", "gate"}));
  EXPECT_EQ(s.region, (std::vector<int>{0, 1}));
}

void expect_error_mentions(const std::string& file, const std::string& where) {
  try {
    silo::dem::read_stl(file);
    ADD_FAILURE() << "read a malformed STL without error (expected " << where << ")";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(where), std::string::npos)
        << "message: '" << error.what() << "', expected '" << where << "'";
  }
}

TEST_F(StlFiles, MalformedAsciiNamesFileAndLine) {
  const std::string head = "solid bad\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n";
  // Line 5: a vertex with two coordinates.
  std::string file =
      write_text("short_vertex.stl", head + "vertex 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n");
  expect_error_mentions(file, file + ":5:");
  // Line 6: a coordinate that is not a number.
  file = write_text("bad_number.stl", head + "vertex 1 0 0\nvertex 0 1x 0\nendloop\nendfacet\nendsolid\n");
  expect_error_mentions(file, file + ":6:");
  // Line 7: a fourth vertex where 'endloop' belongs.
  file = write_text("quad.stl", head + "vertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\n");
  expect_error_mentions(file, file + ":7:");
  // Cut off inside a facet: the error points at the last line (5).
  file = write_text("truncated.stl", head + "vertex 1 0 0\n");
  expect_error_mentions(file, file + ":5:");
  // Line 1: not an STL at all.
  file = write_text("not_stl.stl", "hello world\n");
  expect_error_mentions(file, file + ":1:");
  // Empty file.
  file = write_text("empty.stl", "");
  expect_error_mentions(file, file);
}

TEST_F(StlFiles, TruncatedBinaryNamesTheFile) {
  SurfaceTriangulation s;
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.triangles = {{0, 1, 2}, {0, 1, 2}};
  silo::dem::write_stl(s, path("whole.stl"), "binary");
  std::string bytes = silo::testing::read_file_bytes(path("whole.stl"));
  bytes.resize(bytes.size() - 7);  // cut into the last record
  const std::string file = write_text("cut.stl", bytes);
  expect_error_mentions(file, file);
}

TEST_F(StlFiles, MissingFileThrowsNamingIt) {
  const std::string missing = path("does_not_exist.stl");
  EXPECT_THROW(silo::dem::read_stl(missing), std::runtime_error);
  expect_error_mentions(missing, missing);
  SurfaceTriangulation s;
  EXPECT_THROW(silo::dem::write_stl(s, path("no_such_dir/out.stl")), std::runtime_error);
}

TEST(ReferenceMeshes, CommittedFilesMatchTheGenerator) {
  for (const int d_mm : {40, 50, 60}) {
    SiloGeometry g;
    g.orifice_diameter_m = 1e-3 * d_mm;
    const std::string file = std::string(SILO_REFERENCE_MESH_DIR) + "/silo_d" + std::to_string(d_mm) + ".stl";
    ASSERT_TRUE(fs::exists(file)) << file
                                  << " missing: run build/meshes/generate_reference_meshes meshes/reference";
    const SurfaceTriangulation generated = silo::geometry::generate_wall_mesh(g, {64, 0.0});
    expect_same_surface(generated, silo::dem::read_stl(file), g.top_z_m());

    // The Gmsh file holds the same surface exactly, with its regions as physical groups.
    const std::string msh = std::string(SILO_REFERENCE_MESH_DIR) + "/silo_d" + std::to_string(d_mm) + ".msh";
    ASSERT_TRUE(fs::exists(msh)) << msh
                                 << " missing: run build/meshes/generate_reference_meshes meshes/reference";
    const SurfaceTriangulation read = silo::dem::read_gmsh(msh);
    ASSERT_EQ(read.vertices.size(), generated.vertices.size()) << msh;
    for (std::size_t v = 0; v < generated.vertices.size(); ++v) {
      ASSERT_EQ(read.vertices[v], generated.vertices[v]) << msh << ": vertex " << v;
    }
    EXPECT_EQ(read.triangles, generated.triangles) << msh;
    EXPECT_EQ(read.region, generated.region) << msh;
    EXPECT_EQ(read.region_names, (std::vector<std::string>{"barrel", "hopper"})) << msh;
  }
}

}  // namespace

// Writes the reference DEM wall meshes of the study's three silos (default geometry: 150 mm barrel,
// 500 mm high, hopper 55 deg to the horizontal; orifices 40, 50 and 60 mm; 64 segments) in metres, each
// as a binary STL file (silo_dNN.stl, no regions) and as a Gmsh MSH 4.1 ASCII file (silo_dNN.msh, with
// the regions as physical surfaces "barrel" and "hopper"):
//   build/meshes/generate_reference_meshes meshes/reference
#include "silo/dem/surface_triangulation.hpp"
#include "silo/geometry/silo_geometry.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIRECTORY\n", argc > 0 ? argv[0] : "generate_reference_meshes");
    return 2;
  }
  try {
    const std::filesystem::path directory(argv[1]);
    std::filesystem::create_directories(directory);
    const silo::geometry::WallMeshResolution resolution{64, 0.0};
    for (const int orifice_mm : {40, 50, 60}) {
      silo::geometry::SiloGeometry geometry;
      geometry.orifice_diameter_m = 1e-3 * orifice_mm;
      const silo::dem::SurfaceTriangulation mesh = silo::geometry::generate_wall_mesh(geometry, resolution);
      const std::string stem = "silo_d" + std::to_string(orifice_mm);
      const std::filesystem::path file = directory / (stem + ".stl");
      const std::filesystem::path msh = directory / (stem + ".msh");
      std::ostringstream header;
      header << "silo inner wall, m, D=" << geometry.barrel_inner_diameter_m
             << " H=" << geometry.barrel_height_m << " alpha=" << geometry.hopper_angle_to_horizontal_deg
             << "deg d_o=" << geometry.orifice_diameter_m << " N=" << resolution.circumferential_segments;
      silo::dem::write_stl(mesh, file.string(), header.str());
      silo::dem::write_gmsh(mesh, msh.string());
      std::printf("%s, %s: %zu vertices, %zu triangles, transition z_t = %.6f m, top z = %.6f m\n",
                  file.string().c_str(), msh.filename().string().c_str(), mesh.vertices.size(),
                  mesh.triangles.size(), geometry.transition_z_m(), geometry.top_z_m());
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "generate_reference_meshes: %s\n", error.what());
    return 1;
  }
  return 0;
}

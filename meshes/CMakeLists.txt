# silo_geometry: the one silo geometry description (barrel, hopper, wall identity, sensors) and the
# DEM wall mesh generated from it. Depends only on silo_dem (for SurfaceTriangulation and STL I/O)
# and Eigen.
add_library(silo_geometry STATIC
  src/silo_geometry.cpp
  src/wall_mesh.cpp)
target_include_directories(silo_geometry PUBLIC include)
target_link_libraries(silo_geometry PUBLIC silo_dem PRIVATE silo_warnings)

# Writes meshes/reference/silo_d{40,50,60}.stl:
#   build/meshes/generate_reference_meshes meshes/reference
add_executable(generate_reference_meshes src/generate_reference_meshes.cpp)
target_link_libraries(generate_reference_meshes PRIVATE silo_geometry silo_warnings)

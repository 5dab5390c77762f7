# The DEM core: no deal.II here (Eigen, OpenMP and the standard library only), so it builds and
# tests in seconds.
add_library(silo_dem STATIC
  src/materials.cpp
  src/shape.cpp
  src/walls.cpp
  src/checkpoint.cpp
  src/stl_io.cpp
  src/gmsh_io.cpp
  src/time_step.cpp
  src/simulation.cpp
  src/integrator.cpp
  src/neighbor_search.cpp
  src/contact_forces.cpp
  src/insertion.cpp
  src/silo_discharge.cpp
  src/instruments.cpp)
target_include_directories(silo_dem PUBLIC include)
target_link_libraries(silo_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE silo_warnings silo_sanitizers)
if(SILO_SANITIZE)
  target_link_libraries(silo_dem PUBLIC silo_sanitizers)
endif()

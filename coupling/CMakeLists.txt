# silo_coupling: the DEM run's wall loads onto the shell (the only module that knows both the DEM's
# outputs and deal.II): the readers of a run's dem/ files, the conservative load transfer, the load
# cases (rest, discharge mean, discharge envelope, EN 1991-4 of the same beans) and the verdict.
add_library(silo_coupling STATIC
  src/dem_output.cpp
  src/load_cases.cpp
  src/traction_projection.cpp
  src/wall_assessment.cpp
  src/wall_load_transfer.cpp)
target_include_directories(silo_coupling PUBLIC include)
target_link_libraries(silo_coupling
  PUBLIC silo_fem silo_geometry silo_dealii nlohmann_json::nlohmann_json
  PRIVATE silo_warnings silo_sanitizers)

# silo_fem: the deal.II shell model of the barrel and hopper. So far: the midsurface mesh
# (shell_mesh), its exact cone manifold, and the wall identity of a midsurface point. Knows nothing of
# particles: its geometry comes from silo_geometry.
add_library(silo_fem STATIC
  src/conical_manifold.cpp
  src/reissner_mindlin_shell.cpp
  src/shell_mesh.cpp)
target_include_directories(silo_fem PUBLIC include)
target_link_libraries(silo_fem PUBLIC silo_geometry silo_dealii PRIVATE silo_warnings silo_sanitizers)

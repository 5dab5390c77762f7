add_executable(test_meshes
  test_silo_geometry.cpp
  test_wall_mesh.cpp
  test_stl_io.cpp
  test_gmsh_io.cpp)
target_link_libraries(test_meshes PRIVATE silo_geometry GTest::gtest_main silo_warnings
  silo_sanitizers)
# The committed reference meshes, checked against the generator.
target_compile_definitions(test_meshes PRIVATE
  SILO_REFERENCE_MESH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../meshes/reference")
gtest_discover_tests(test_meshes PROPERTIES LABELS meshes ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

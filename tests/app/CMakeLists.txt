add_executable(test_app
  test_parameters.cpp
  test_output.cpp)
target_link_libraries(test_app PRIVATE silo_app silo_dealii GTest::gtest_main silo_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
vtk_module_autoinit(TARGETS test_app MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_definitions(test_app PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

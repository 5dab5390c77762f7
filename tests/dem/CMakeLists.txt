add_executable(test_dem
  test_contact_laws.cpp
  test_walls.cpp)
target_link_libraries(test_dem PRIVATE silo_dem GTest::gtest_main silo_warnings silo_sanitizers)
target_compile_definitions(test_dem PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_dem DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dem;unit")

add_executable(test_dem
  test_contact_laws.cpp
  test_walls.cpp
  test_determinism.cpp
  test_clumps.cpp
  test_instruments.cpp
  test_checkpoint.cpp
  test_capillary.cpp
  test_size_spread.cpp
  test_wall_compliance.cpp)
target_link_libraries(test_dem PRIVATE silo_dem GTest::gtest_main silo_warnings silo_sanitizers)
target_compile_definitions(test_dem PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_dem DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dem ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# Bed-scale physics (thousands of beans): too slow for the sanitizer build, run in Release only.
add_executable(test_dem_bed
  test_column.cpp)
target_link_libraries(test_dem_bed PRIVATE silo_dem GTest::gtest_main silo_warnings)
target_compile_definitions(test_dem_bed PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_dem_bed DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bed ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

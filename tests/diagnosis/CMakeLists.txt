add_executable(test_diagnosis
  test_recording.cpp
  test_instrument_models.cpp
  test_mismatch.cpp
  test_explanation.cpp
  test_fit.cpp)
target_link_libraries(test_diagnosis PRIVATE silo_diagnosis GTest::gtest_main silo_warnings silo_sanitizers)
target_compile_definitions(test_diagnosis PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_diagnosis DISCOVERY_TIMEOUT 60 PROPERTIES LABELS diagnosis)

add_executable(test_app
  test_parameters.cpp
  test_output.cpp
  test_validation_table.cpp)
target_link_libraries(test_app PRIVATE silo_app silo_dealii GTest::gtest_main silo_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
vtk_module_autoinit(TARGETS test_app MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_definitions(test_app PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The `silo` command as a user runs it.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json silo_warnings)
target_compile_definitions(test_cli PRIVATE SILO_EXECUTABLE="$<TARGET_FILE:silo>" SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli silo)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The reference silo's procedure judged against physics: runs of thousands of beans (a minute or
# more each), label `silo`.
add_executable(test_reference_silo test_reference_silo.cpp)
target_link_libraries(test_reference_silo PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json silo_warnings)
target_compile_definitions(test_reference_silo PRIVATE SILO_EXECUTABLE="$<TARGET_FILE:silo>")
add_dependencies(test_reference_silo silo)
gtest_discover_tests(test_reference_silo DISCOVERY_TIMEOUT 60 PROPERTIES LABELS silo TIMEOUT 1500
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# `silo validate --quick`: the twelve conditions' quick validation set (200-bean charges, two seeds
# each, about 2-3 min on 2 cores), label `validate`.
add_executable(test_validate test_validate.cpp)
target_link_libraries(test_validate PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json silo_warnings)
target_compile_definitions(test_validate PRIVATE SILO_EXECUTABLE="$<TARGET_FILE:silo>" SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_validate silo)
gtest_discover_tests(test_validate DISCOVERY_TIMEOUT 60 PROPERTIES LABELS validate TIMEOUT 1200
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# `silo conceal` and `silo diagnose` on the quick 200-bean case (about a minute on 2 cores), label
# `diagnose`.
add_executable(test_diagnose test_diagnose.cpp)
target_link_libraries(test_diagnose PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json silo_warnings)
target_compile_definitions(test_diagnose PRIVATE SILO_EXECUTABLE="$<TARGET_FILE:silo>" SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_diagnose silo)
gtest_discover_tests(test_diagnose DISCOVERY_TIMEOUT 60 PROPERTIES LABELS diagnose TIMEOUT 600
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The coupling's tests: conservation of the transferred loads, refusal of a foreign shell, the
# envelope, the Janssen fit of a settled bed. MPI and PETSc are initialised once (the fem tests' main).
add_executable(test_coupling ../fem/fem_test_main.cpp test_coupling.cpp)
target_link_libraries(test_coupling PRIVATE silo_coupling silo_fem silo_geometry silo_dealii GTest::gtest
  silo_warnings silo_sanitizers)
gtest_discover_tests(test_coupling DISCOVERY_TIMEOUT 120 PROPERTIES LABELS coupling
  ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

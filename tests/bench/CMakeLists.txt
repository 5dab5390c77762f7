# The Python readers the bench tables share, the tables of results/paper/README.md against the
# scripts that print them, and the paper decks against cases/paper/make_decks.py (standard library only).
find_program(SILO_PYTHON3 python3 REQUIRED)
add_test(NAME bench.silo_results COMMAND ${SILO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_silo_results.py)
# PYTHONDONTWRITEBYTECODE: the test imports modules from the source tree and must not write there.
set_tests_properties(bench.silo_results PROPERTIES LABELS bench ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
# bench/calibrate's friction fit on made-up grid points with a closed-form optimum (about 2 s).
add_test(NAME bench.calibrate COMMAND ${SILO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_calibrate.py)
set_tests_properties(bench.calibrate PROPERTIES LABELS bench ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
# bench/wall-pressure-profile on a made-up run with a closed-form pressure field (under a second).
add_test(NAME bench.wall_pressure_profile COMMAND ${SILO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_wall_pressure_profile.py)
set_tests_properties(bench.wall_pressure_profile PROPERTIES LABELS bench ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
# bench/friction-scan on a 40-bean deck (a few seconds): combinations, the table, refusals.
add_test(NAME bench.friction_scan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_friction_scan.sh ${PROJECT_SOURCE_DIR}
                                          ${CMAKE_BINARY_DIR})
set_tests_properties(bench.friction_scan PROPERTIES LABELS bench)
# bench/validation-campaign's parking: two 18 s sittings on the 12 % full decks, the second from an
# empty folder continuing the first's parked runs (about a minute, both cores).
add_test(NAME bench.validation_campaign COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_validation_campaign.sh
                                                ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(bench.validation_campaign PROPERTIES LABELS bench RUN_SERIAL TRUE)

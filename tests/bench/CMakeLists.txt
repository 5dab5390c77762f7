# The Python readers the bench tables share, and the tables of results/paper/README.md against the
# scripts that print them (standard library only).
find_program(SILO_PYTHON3 python3 REQUIRED)
add_test(NAME bench.silo_results COMMAND ${SILO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_silo_results.py)
set_tests_properties(bench.silo_results PROPERTIES LABELS bench)

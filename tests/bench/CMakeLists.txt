# The Python readers the bench tables share, the tables of results/paper/README.md against the
# scripts that print them, and the paper decks against cases/paper/make_decks.py (standard library only).
find_program(SILO_PYTHON3 python3 REQUIRED)
add_test(NAME bench.silo_results COMMAND ${SILO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_silo_results.py)
# PYTHONDONTWRITEBYTECODE: the test imports modules from the source tree and must not write there.
set_tests_properties(bench.silo_results PROPERTIES LABELS bench ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)

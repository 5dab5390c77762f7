# Benchmarks: programs that print figures, never pass/fail tests. deal.II-free (silo_dem and
# silo_geometry only), so they build in the DEM-only configuration:
#   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DSILO_DEM_ONLY=ON -DSILO_BUILD_TESTS=OFF
#   cmake --build build-bench --target dem_throughput
#   build-bench/bench/dem_throughput --quick
# bench/run-dem-throughput does all of this and records the machine with the figures.
add_executable(dem_throughput dem_throughput.cpp)
target_link_libraries(dem_throughput PRIVATE silo_dem silo_geometry silo_warnings)

# The machine's floors for a DEM step (memory bandwidth, one contact's arithmetic): what
# results/bench/limit_estimate_*.md reads the throughput against.
add_executable(dem_limits dem_limits.cpp)
target_link_libraries(dem_limits PRIVATE silo_dem silo_warnings)

# The shell model's half of the CalculiX side-by-side (bench/calculix/run-comparison); needs deal.II.
if(NOT SILO_DEM_ONLY)
  add_executable(shell_peer_cases shell_peer_cases.cpp)
  target_link_libraries(shell_peer_cases PRIVATE silo_fem silo_dealii silo_warnings)
endif()

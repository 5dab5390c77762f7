# The diagnosis: what a rig's recordings say against the simulation. Reading a recording, the
# instruments' own physics, locating the mismatches, the candidates' fit and selection. No deal.II
# here (the standard library, dem/ and NLopt only), so it builds and tests with dem/ in the sanitizer build.
add_library(silo_diagnosis STATIC
  src/recording.cpp
  src/instrument_models.cpp
  src/mismatch.cpp
  src/explanation.cpp
  src/fit.cpp)
target_include_directories(silo_diagnosis PUBLIC include)
target_link_libraries(silo_diagnosis PUBLIC silo_dem PRIVATE ${SILO_NLOPT} silo_warnings silo_sanitizers)
if(SILO_SANITIZE)
  target_link_libraries(silo_diagnosis PUBLIC silo_sanitizers)
endif()

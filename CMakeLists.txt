cmake_minimum_required(VERSION 3.25)
project(silo VERSION 0.1.0 DESCRIPTION "Coupled DEM-FEM silo wall stress analysis" LANGUAGES CXX)

# ---------------------------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------------------------
option(SILO_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(SILO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SILO_DEM_ONLY "Build only the deal.II-free parts (dem/, meshes/, diagnosis/ and their tests)" OFF)
option(SILO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SILO_BUILD_BENCH "Build the benchmarks in bench/" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

include(cmake/SiloWarnings.cmake)

# ---------------------------------------------------------------------------------------------
# Dependencies: Debian 12 packages only (scripts/install-deps.sh installs what is missing)
# ---------------------------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# The diagnosis's fits: NLopt's C++ interface (nlopt.hpp, libnlopt-cxx-dev). Debian installs two
# NLopt package configurations, nlopt (the C library, NLopt::nlopt) and nlopt_cxx
# (NLopt::nlopt_cxx); nlopt.hpp wraps the C interface, so either library serves it.
find_package(NLopt 2.7 REQUIRED CONFIG)
if(TARGET NLopt::nlopt_cxx)
  set(SILO_NLOPT NLopt::nlopt_cxx)
else()
  set(SILO_NLOPT NLopt::nlopt)
endif()

if(NOT SILO_DEM_ONLY)
  find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
  # Debian's deal.II config names its imported targets but leaves defining them to this file.
  include(${DEAL_II_TARGET_CONFIG})
  find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  # deal.II's imported target with its include directories marked SYSTEM, so that warnings in
  # its headers do not fail a -Werror build of ours.
  add_library(silo_dealii INTERFACE)
  target_link_libraries(silo_dealii INTERFACE ${DEAL_II_TARGET_RELEASE})
  target_include_directories(silo_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
endif()

if(SILO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

# ---------------------------------------------------------------------------------------------
# Modules: one library each
# ---------------------------------------------------------------------------------------------
add_subdirectory(dem)      # silo_dem: particles, contacts, walls, integration (Eigen, OpenMP)
add_subdirectory(meshes)   # silo_geometry: the one silo geometry description and its wall mesh
add_subdirectory(diagnosis)  # silo_diagnosis: recordings, instrument models, mismatches
if(NOT SILO_DEM_ONLY)
  add_subdirectory(fem)    # silo_fem: the shell model of the wall (deal.II)
  add_subdirectory(coupling)  # silo_coupling: DEM wall loads onto the shell, load cases, verdict
  add_subdirectory(app)    # silo_app + the `silo` executable (parameters, output, CLI)
endif()
if(SILO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SILO_BUILD_TESTS)
  add_subdirectory(tests)
endif()

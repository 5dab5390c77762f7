# The `silo` command: a thin layer over the libraries (parameters, output files, CLI).

# The quick preset of the study's 12 % / 40 mm condition is compiled into the binary so that
# `silo dem` and `silo fem` run without any file.
# `silo run --full` runs the same condition with the study's whole 7 kg charge, also compiled in.
set(SILO_DEFAULT_CASE ${PROJECT_SOURCE_DIR}/cases/paper/soy12_d40_quick.prm)
set(SILO_FULL_CASE ${PROJECT_SOURCE_DIR}/cases/paper/soy12_d40.prm)
file(READ ${SILO_DEFAULT_CASE} SILO_DEFAULT_CASE_TEXT)
file(READ ${SILO_FULL_CASE} SILO_FULL_CASE_TEXT)
configure_file(src/embedded_default_case.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_default_case.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SILO_DEFAULT_CASE} ${SILO_FULL_CASE})

# How the DEM engine is compiled, part of its identity (cmake/GitVersion.cmake).
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(SILO_ENGINE_FLAGS "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} \
${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} sanitize=${SILO_SANITIZE}")
# The git commit is read at every build (not only at configure time), so --version and the manifest
# name the commit the binary was built from.
add_custom_target(silo_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp
          -DVERSION=${PROJECT_VERSION} "-DENGINE_FLAGS=${SILO_ENGINE_FLAGS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/GitVersion.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "Reading the git commit")

add_library(silo_app STATIC
  src/parameters.cpp
  src/output_directory.cpp
  src/csv_writer.cpp
  src/manifest.cpp
  src/particle_vtk_writer.cpp
  src/dem_driver.cpp
  src/fem_driver.cpp
  src/figures.cpp
  src/report.cpp
  src/validate.cpp
  src/diagnose.cpp
  src/validation_table.cpp
  src/shell_outputs.cpp
  src/wall_check.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_default_case.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_dependencies(silo_app silo_git_version)
target_include_directories(silo_app PUBLIC include)
target_link_libraries(silo_app
  PUBLIC silo_dem silo_geometry silo_fem silo_coupling silo_diagnosis nlohmann_json::nlohmann_json
  PRIVATE silo_dealii VTK::CommonCore VTK::CommonDataModel VTK::IOXML silo_warnings)
vtk_module_autoinit(TARGETS silo_app MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

add_executable(silo src/main.cpp)
target_link_libraries(silo PRIVATE silo_app silo_dealii CLI11::CLI11 silo_warnings)
# `silo validate` finds its default validation set and measured outcomes in the source tree.
target_compile_definitions(silo PRIVATE SILO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(silo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

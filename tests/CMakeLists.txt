# GoogleTest suites, one folder per module. Each test is a physics or behaviour check that can fail.
include(GoogleTest)
add_subdirectory(dem)
add_subdirectory(meshes)
if(NOT SILO_DEM_ONLY)
  add_subdirectory(fem)
  add_subdirectory(app)
  add_subdirectory(bench)  # once, in the full build (not again in the sanitizer one)
endif()

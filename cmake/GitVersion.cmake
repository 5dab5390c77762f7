# Writes OUTPUT (a C++ file with silo::app::version(), git_commit() and dem_engine()) from the current
# git commit and the DEM engine's sources,
# touching it only when the text changes, so the build stays incremental. Run at every build:
#   cmake -DSOURCE_DIR=... -DOUTPUT=... -DVERSION=... -DENGINE_FLAGS=... -P GitVersion.cmake
set(commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND head)
    set(commit ${head})
    # results/ holds run outputs that the bench scripts write into the tree (bench/run-paper-decks
    # builds while a finished deck's results wait to be committed); nothing there is compiled, so
    # changes there do not make the binary "-dirty".
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no -- . ":(exclude)results"
                    WORKING_DIRECTORY ${SOURCE_DIR}
                    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(changes)
      set(commit "${commit}-dirty")
    endif()
  endif()
endif()
# The DEM engine's identity: a hash of everything that decides what a DEM run writes (the engine,
# the geometry, the deck reader, the driver and its file writers, the build's settings) and of how it
# is compiled (ENGINE_FLAGS: the compiler, the build type and its flags). Two binaries of one identity
# run a deck to bitwise the same files, whatever their commits, so a run is kept or resumed by it
# (silo dem --resume, silo validate --resume, silo diagnose): a commit that changes only the shell
# model or the diagnosis does not make a campaign's runs stale.
set(engine_files "")
foreach(pattern dem/*.hpp dem/*.cpp meshes/*.hpp meshes/*.cpp)
  file(GLOB_RECURSE found RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/${pattern})
  list(APPEND engine_files ${found})
endforeach()
# The app's part: the driver, the deck reader, the writers, and the headers they include.
foreach(unit dem_driver parameters csv_writer output_directory manifest particle_vtk_writer)
  list(APPEND engine_files app/src/${unit}.cpp app/include/silo/app/${unit}.hpp)
endforeach()
list(APPEND engine_files app/include/silo/app/stop_signal.hpp app/include/silo/app/version.hpp CMakeLists.txt
     dem/CMakeLists.txt meshes/CMakeLists.txt cmake/SiloWarnings.cmake)
list(SORT engine_files)
set(engine_text "${ENGINE_FLAGS}")
foreach(f IN LISTS engine_files)
  if(EXISTS ${SOURCE_DIR}/${f})
    file(SHA1 ${SOURCE_DIR}/${f} h)
    string(APPEND engine_text "\n${f} ${h}")
  endif()
endforeach()
string(SHA1 engine "${engine_text}")
string(SUBSTRING ${engine} 0 12 engine)

set(text "// Generated at build time by cmake/GitVersion.cmake.
#include \"silo/app/version.hpp\"

namespace silo::app {
const char* version() { return \"${VERSION}\"; }
const char* git_commit() { return \"${commit}\"; }
const char* dem_engine() { return \"${engine}\"; }
}  // namespace silo::app
")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()

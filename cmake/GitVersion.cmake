# Writes OUTPUT (a C++ file with silo::app::version() and git_commit()) from the current git commit,
# touching it only when the text changes, so the build stays incremental. Run at every build:
#   cmake -DSOURCE_DIR=... -DOUTPUT=... -DVERSION=... -P GitVersion.cmake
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
set(text "// Generated at build time by cmake/GitVersion.cmake.
#include \"silo/app/version.hpp\"

namespace silo::app {
const char* version() { return \"${VERSION}\"; }
const char* git_commit() { return \"${commit}\"; }
}  // namespace silo::app
")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()

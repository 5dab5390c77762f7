# Warning and sanitizer flags shared by every target of the project.
add_library(silo_warnings INTERFACE)
target_compile_options(silo_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wunused -Woverloaded-virtual -Wconversion -Wno-sign-conversion -Wnull-dereference
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(SILO_WERROR)
  target_compile_options(silo_warnings INTERFACE -Werror)
endif()

add_library(silo_sanitizers INTERFACE)
if(SILO_SANITIZE)
  target_compile_options(silo_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(silo_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

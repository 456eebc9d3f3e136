# Project-wide build options: warnings, -Werror for CI, sanitizers.
option(ARMAP_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(ARMAP_BUILD_TESTS "Build the test suite" ON)
option(ARMAP_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(ARMAP_CCACHE "Compile through ccache when it is installed" ON)

# A rebuild in a second checkout (a git worktree, CI's clean clone on a warm machine) reuses the
# first one's objects; with ccache's base_dir set to the parent of the checkouts the cache keys
# do not contain the checkout's path.
if(ARMAP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(ARMAP_CCACHE_PROGRAM ccache)
  if(ARMAP_CCACHE_PROGRAM)
    set(CMAKE_C_COMPILER_LAUNCHER ${ARMAP_CCACHE_PROGRAM})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${ARMAP_CCACHE_PROGRAM})
  endif()
endif()
# Modelled on Cyclone DDS's SANITIZER cache variable: a comma-separated list handed to -fsanitize=.
set(ARMAP_SANITIZER "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")

add_library(armap_warnings INTERFACE)
target_compile_options(armap_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wunused -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
  -Wimplicit-fallthrough)
if(ARMAP_WERROR)
  target_compile_options(armap_warnings INTERFACE -Werror)
endif()

if(ARMAP_SANITIZER)
  string(REPLACE "," ";" _armap_san_list "${ARMAP_SANITIZER}")
  foreach(_san IN LISTS _armap_san_list)
    if(NOT _san MATCHES "^(address|undefined|thread|leak)$")
      message(FATAL_ERROR "ARMAP_SANITIZER: unknown sanitizer '${_san}' (expected address, undefined, thread, leak)")
    endif()
  endforeach()
  add_compile_options(-fsanitize=${ARMAP_SANITIZER} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ARMAP_SANITIZER})
endif()

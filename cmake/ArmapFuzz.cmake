# libFuzzer targets and their corpus regression runners (tests/fuzz/README.md).
#
# armap_fuzz_target(NAME SOURCES ... [DEPS ...] CORPUS dir [FINDINGS dir])
#
# Always (any compiler, the default gcc CI build included): NAME_regression, the target's
# LLVMFuzzerTestOneInput linked with fuzz_regression_main.cpp, which feeds it every file of CORPUS.
# It is registered with ctest (label fuzz-regression), so every committed corpus file, and every
# reproducer of a past finding, is run on each CI build.
#
# FINDINGS: reproducers of open findings in code not yet fixed by its owner. Each file is its own
# ctest (NAME_finding_FILE, label fuzz-finding) marked WILL_FAIL: it passes while the input still
# crashes, and fails the day the bug is fixed, which is the cue to move the file into CORPUS.
#
# With ARMAP_FUZZ=ON (clang only): NAME, the libFuzzer binary (-fsanitize=fuzzer,address,undefined).
# The libraries in DEPS are the code under test, so they get libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link) too; ASan+UBSan reach them through ARMAP_SANITIZER, which such a
# build must set to address,undefined (checked below) so every object in it agrees.

set(ARMAP_FUZZ_REGRESSION_MAIN "${CMAKE_CURRENT_LIST_DIR}/../tests/fuzz/fuzz_regression_main.cpp")

if(ARMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ARMAP_FUZZ=ON needs clang (libFuzzer); configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT ARMAP_SANITIZER MATCHES "address" OR NOT ARMAP_SANITIZER MATCHES "undefined")
    message(FATAL_ERROR "ARMAP_FUZZ=ON needs -DARMAP_SANITIZER=address,undefined so the libraries "
                        "under test are built with the same sanitizers as the fuzzers")
  endif()
endif()

function(armap_fuzz_target name)
  cmake_parse_arguments(ARG "" "CORPUS;FINDINGS" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES OR NOT ARG_CORPUS)
    message(FATAL_ERROR "armap_fuzz_target(${name}): SOURCES and CORPUS are required")
  endif()
  get_filename_component(corpus "${ARG_CORPUS}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT IS_DIRECTORY "${corpus}")
    message(FATAL_ERROR "armap_fuzz_target(${name}): corpus folder ${corpus} does not exist")
  endif()

  add_executable(${name}_regression ${ARG_SOURCES} ${ARMAP_FUZZ_REGRESSION_MAIN})
  target_link_libraries(${name}_regression PRIVATE armap_warnings ${ARG_DEPS})
  add_test(NAME ${name}_regression COMMAND ${name}_regression "${corpus}")
  set_tests_properties(${name}_regression PROPERTIES LABELS "fuzz-regression" TIMEOUT 300)

  if(ARG_FINDINGS)
    get_filename_component(findings "${ARG_FINDINGS}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    file(GLOB finding_files CONFIGURE_DEPENDS "${findings}/*")
    foreach(finding IN LISTS finding_files)
      get_filename_component(finding_name "${finding}" NAME_WE)
      add_test(NAME ${name}_finding_${finding_name} COMMAND ${name}_regression "${finding}")
      set_tests_properties(${name}_finding_${finding_name} PROPERTIES LABELS "fuzz-finding" WILL_FAIL TRUE TIMEOUT 60)
    endforeach()
  endif()

  if(ARMAP_FUZZ)
    add_executable(${name} ${ARG_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE armap_warnings ${ARG_DEPS})
    foreach(dep IN LISTS ARG_DEPS)
      if(TARGET ${dep})
        get_target_property(dep_type ${dep} TYPE)
        get_target_property(dep_imported ${dep} IMPORTED)
        if(dep_type STREQUAL "STATIC_LIBRARY" AND NOT dep_imported)
          get_target_property(dep_opts ${dep} COMPILE_OPTIONS)
          if(NOT dep_opts MATCHES "fuzzer-no-link")
            set_property(TARGET ${dep} APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
          endif()
        endif()
      endif()
    endforeach()
  endif()
endfunction()

# The version every tool prints for --version: project(VERSION) and `git describe` of the
# checkout. The describe is re-read on every build (a commit, a checkout or an edit changes it)
# by cmake/write_build_version.cmake, which rewrites the generated source only when its text
# changes, so an unchanged checkout recompiles nothing. Without git (a source tarball) the
# version says so.
find_package(Git QUIET)
set(ARMAP_BUILD_VERSION_CPP "${PROJECT_BINARY_DIR}/generated/armap_build_version.cpp")
set(_armap_version_args
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${ARMAP_BUILD_VERSION_CPP}
  -DVERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
  -P ${CMAKE_CURRENT_LIST_DIR}/write_build_version.cmake)
# At configure time too, so the file exists before the first build.
execute_process(COMMAND ${CMAKE_COMMAND} ${_armap_version_args})
add_custom_target(armap_build_version
  COMMAND ${CMAKE_COMMAND} ${_armap_version_args}
  BYPRODUCTS ${ARMAP_BUILD_VERSION_CPP}
  COMMENT "Reading the git version"
  VERBATIM)

# Finds the OpenCV modules the feature-matching test uses from Debian's split packages
# (libopencv-{core,imgproc,imgcodecs,features2d,calib3d}-dev), which ship headers and libraries but
# not OpenCVConfig.cmake (that comes only with the whole libopencv-dev). Defines
# OpenCVSplit_FOUND and the imported target OpenCVSplit::OpenCVSplit.
find_path(OpenCVSplit_INCLUDE_DIR opencv2/features2d.hpp PATH_SUFFIXES opencv4)
set(_opencv_split_libraries "")
set(_opencv_split_vars OpenCVSplit_INCLUDE_DIR)
foreach(_module calib3d features2d imgcodecs imgproc flann core)
  find_library(OpenCVSplit_${_module}_LIBRARY NAMES opencv_${_module})
  list(APPEND _opencv_split_libraries ${OpenCVSplit_${_module}_LIBRARY})
  list(APPEND _opencv_split_vars OpenCVSplit_${_module}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVSplit REQUIRED_VARS ${_opencv_split_vars})
if(OpenCVSplit_FOUND AND NOT TARGET OpenCVSplit::OpenCVSplit)
  add_library(OpenCVSplit::OpenCVSplit INTERFACE IMPORTED)
  set_target_properties(OpenCVSplit::OpenCVSplit PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCVSplit_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_opencv_split_libraries}")
endif()

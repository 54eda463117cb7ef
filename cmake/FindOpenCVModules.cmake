# Finds the OpenCV modules installed from Debian's per-module packages
# (libopencv-<module>-dev). Those packages ship headers and libraries but not
# OpenCVConfig.cmake, which only the whole libopencv-dev brings; so this
# module defines the imported targets opencv::<module> itself.
#   find_package(OpenCVModules REQUIRED COMPONENTS core imgproc ...)
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(OpenCVModules_LIBRARIES "")
set(_missing "")
foreach(module IN LISTS OpenCVModules_FIND_COMPONENTS)
  find_library(OpenCVModules_${module}_LIBRARY NAMES opencv_${module})
  if(OpenCVModules_${module}_LIBRARY AND OpenCVModules_INCLUDE_DIR)
    set(OpenCVModules_${module}_FOUND TRUE)
    if(NOT TARGET opencv::${module})
      add_library(opencv::${module} UNKNOWN IMPORTED)
      set_target_properties(opencv::${module} PROPERTIES
        IMPORTED_LOCATION "${OpenCVModules_${module}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCVModules_INCLUDE_DIR}")
    endif()
    list(APPEND OpenCVModules_LIBRARIES opencv::${module})
  else()
    list(APPEND _missing "libopencv-${module}-dev")
  endif()
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVModules
  REQUIRED_VARS OpenCVModules_INCLUDE_DIR
  HANDLE_COMPONENTS
  REASON_FAILURE_MESSAGE "install ${_missing} (scripts/install-deps does this)")

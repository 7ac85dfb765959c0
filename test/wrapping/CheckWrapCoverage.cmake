#==========================================================================
# CheckWrapCoverage.cmake -- run in script mode (cmake -P), at configure time
# and as the test TSurfacesWrappingCoverageTest.
#
# Every public filter header of include/ must have a .wrap file of the same
# name in wrapping/: itkTSurface*ImageFilter.h and itkTSurfaceImageToMeshFilter.h.
# And every .wrap file must wrap a header of include/: what is not installed
# (the phantoms and the other test support of test/support/) cannot be wrapped,
# since ITK's wrapping only sees the module's include directory. Prints the
# pairs found; stops with an error naming each header without a .wrap file and
# each .wrap file without a header in include/.
#
# Inputs (-D): TSW_INCLUDE_DIR, TSW_WRAP_DIR
#==========================================================================
cmake_minimum_required(VERSION 3.16)

if(NOT TSW_INCLUDE_DIR OR NOT TSW_WRAP_DIR)
  message(FATAL_ERROR "CheckWrapCoverage.cmake: TSW_INCLUDE_DIR and TSW_WRAP_DIR are required")
endif()

file(GLOB _tsw_headers
  "${TSW_INCLUDE_DIR}/itkTSurface*ImageFilter.h"
  "${TSW_INCLUDE_DIR}/itkTSurfaceImageToMeshFilter.h"
  )
list(REMOVE_DUPLICATES _tsw_headers)
list(SORT _tsw_headers)
if(NOT _tsw_headers)
  message(FATAL_ERROR "No public filter header found in ${TSW_INCLUDE_DIR}")
endif()

set(_tsw_missing "")
foreach(_tsw_header ${_tsw_headers})
  get_filename_component(_tsw_name "${_tsw_header}" NAME_WE)
  if(EXISTS "${TSW_WRAP_DIR}/${_tsw_name}.wrap")
    message(STATUS "wrapped: ${_tsw_name}.h -> wrapping/${_tsw_name}.wrap")
  else()
    list(APPEND _tsw_missing "${_tsw_name}")
  endif()
endforeach()

file(GLOB _tsw_wrap_files "${TSW_WRAP_DIR}/*.wrap")
list(SORT _tsw_wrap_files)
set(_tsw_unwrappable "")
foreach(_tsw_wrap_file ${_tsw_wrap_files})
  get_filename_component(_tsw_name "${_tsw_wrap_file}" NAME_WE)
  if(NOT EXISTS "${TSW_INCLUDE_DIR}/${_tsw_name}.h")
    list(APPEND _tsw_unwrappable "${_tsw_name}")
  endif()
endforeach()

set(_tsw_text "")
foreach(_tsw_name ${_tsw_missing})
  string(APPEND _tsw_text "\n  include/${_tsw_name}.h has no wrapping/${_tsw_name}.wrap")
endforeach()
foreach(_tsw_name ${_tsw_unwrappable})
  string(APPEND _tsw_text "\n  wrapping/${_tsw_name}.wrap wraps no installed header (no include/${_tsw_name}.h)")
endforeach()
if(_tsw_text)
  message(FATAL_ERROR "The Python wrapping does not match the public TSurfaces classes:${_tsw_text}\n"
                      "Add the missing .wrap files (see the existing ones in wrapping/); remove the .wrap files "
                      "of classes that are not installed.")
endif()

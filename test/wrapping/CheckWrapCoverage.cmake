#==========================================================================
# CheckWrapCoverage.cmake -- run in script mode (cmake -P), at configure time
# and as the test TSurfacesWrappingCoverageTest.
#
# Every public filter header of include/ must have a .wrap file of the same
# name in wrapping/: itkTSurface*ImageFilter.h, itkTSurfaceImageToMeshFilter.h
# and itkPhantomImageSource.h. Prints the pairs found; stops with an error
# naming each header without a .wrap file.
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
  "${TSW_INCLUDE_DIR}/itkPhantomImageSource.h"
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

if(_tsw_missing)
  set(_tsw_text "")
  foreach(_tsw_name ${_tsw_missing})
    string(APPEND _tsw_text "\n  include/${_tsw_name}.h has no wrapping/${_tsw_name}.wrap")
  endforeach()
  message(FATAL_ERROR "Public TSurfaces classes without Python wrapping:${_tsw_text}\n"
                      "Add the .wrap files (see the existing ones in wrapping/).")
endif()

#==========================================================================
# GenerateWrapInstantiations.cmake -- run in script mode (cmake -P).
#
# Reads every wrapping/*.wrap file the way ITK's wrapping does (one submodule
# per file, in sorted order, WRAPPER_AUTO_INCLUDE_HEADERS on), but with
# stand-ins for ITK's wrapping macros that record "class< template args >"
# instead of producing CastXML/SWIG input. Writes a C++ fragment with
#   - the headers the .wrap files make ITK include,
#   - an explicit instantiation of every declared template, and of its
#     SmartPointer when the wrap method has one (explicit instantiation
#     compiles every member, as the SWIG-generated wrappers would),
#   - tsurfaces_wrapping::CheckWrappedObjects(), which New()s one object of
#     each instantiated itk::Object class and checks GetNameOfClass().
# The fragment is included by TSurfacesWrappingInstantiationTest.cxx.
#
# Inputs (-D):
#   TSW_WRAP_DIR    directory holding the .wrap files
#   TSW_OUTPUT      the fragment to write (rewritten only when it changes)
#   TSW_IMAGE_DIMS  stands for ITK_WRAP_IMAGE_DIMS, comma-separated (default 2,3)
#   TSW_REAL_TYPES  stands for WRAP_ITK_REAL, ITK mnemonics, comma-separated
#                   (default F; F is float, D is double)
#   TSW_INT_TYPES   stands for WRAP_ITK_INT, ITK mnemonics, comma-separated
#                   (default UC,US,SS, the integer types of ITK's Python wheels;
#                   UC, US, UL, ULL are unsigned, SC, SS, SL, SLL signed)
#   TSurfaces_WRAP_TopologyAdaptiveModel  passed on to the .wrap files when set
#
# The emulated subset: itk_wrap_include, itk_wrap_class, itk_wrap_named_class,
# itk_wrap_simple_class, itk_wrap_named_simple_class, itk_wrap_template,
# itk_end_wrap_class, itk_wrap_image_filter, itk_wrap_image_filter_types,
# itk_wrap_image_filter_combinations, itk_wrap_filter_dims and the utility
# macros UNIQUE, INTERSECTION, INCREMENT, DECREMENT. ITK's type variables
# ITKT_*/ITKM_* are defined for the scalar types, itk::Image of them,
# itk::CovariantVector/Vector/Point and images of covariant vectors, spelled as
# ITK's WrapITKTypes.cmake spells them. Any other ITK wrapping macro used in a
# .wrap file stops the script with a message naming it.
#==========================================================================
cmake_minimum_required(VERSION 3.16)

if(NOT TSW_WRAP_DIR OR NOT TSW_OUTPUT)
  message(FATAL_ERROR "GenerateWrapInstantiations.cmake: TSW_WRAP_DIR and TSW_OUTPUT are required")
endif()
if(NOT DEFINED TSW_IMAGE_DIMS OR TSW_IMAGE_DIMS STREQUAL "")
  set(TSW_IMAGE_DIMS "2,3")
endif()
if(NOT DEFINED TSW_REAL_TYPES)
  set(TSW_REAL_TYPES "F")
endif()
if(NOT DEFINED TSW_INT_TYPES)
  set(TSW_INT_TYPES "UC,US,SS")
endif()
file(REMOVE "${TSW_OUTPUT}.error")
string(REPLACE "," ";" _tsw_dims "${TSW_IMAGE_DIMS}")
string(REPLACE "," ";" _tsw_reals "${TSW_REAL_TYPES}")
string(REPLACE "," ";" _tsw_ints "${TSW_INT_TYPES}")

#--------------------------------------------------------------------------
# The wrapping configuration ITK would have (the part the .wrap files read).
#--------------------------------------------------------------------------
set(ITK_WRAP_IMAGE_DIMS ${_tsw_dims})
set(ITK_WRAP_VECTOR_COMPONENTS ${_tsw_dims})
set(ITK_WRAP_IMAGE_DIMS_INCREMENTED ${_tsw_dims})
foreach(_d ${_tsw_dims})
  math(EXPR _dinc "${_d} + 1")
  list(APPEND ITK_WRAP_IMAGE_DIMS_INCREMENTED ${_dinc})
endforeach()
list(REMOVE_DUPLICATES ITK_WRAP_IMAGE_DIMS_INCREMENTED)
set(ITK_WRAP_VECTOR_COMPONENTS_INCREMENTED ${ITK_WRAP_IMAGE_DIMS_INCREMENTED})

set(WRAP_ITK_REAL ${_tsw_reals})
# ITK's WrappingOptions.cmake: WRAP_ITK_INT is the signed and the unsigned integer types switched on.
set(WRAP_ITK_SIGN_INT "")
set(WRAP_ITK_UNSIGNED_INT "")
foreach(_t ${_tsw_ints})
  if(_t MATCHES "^U")
    list(APPEND WRAP_ITK_UNSIGNED_INT ${_t})
  elseif(_t MATCHES "^S")
    list(APPEND WRAP_ITK_SIGN_INT ${_t})
  else()
    message(FATAL_ERROR "GenerateWrapInstantiations.cmake: '${_t}' is no integer type mnemonic (UC, US, SS, ...)")
  endif()
endforeach()
set(WRAP_ITK_INT ${WRAP_ITK_SIGN_INT} ${WRAP_ITK_UNSIGNED_INT})
set(WRAP_ITK_SCALAR ${WRAP_ITK_INT} ${WRAP_ITK_REAL})
set(WRAP_ITK_RGB "")
set(WRAP_ITK_RGBA "")
set(WRAP_ITK_COMPLEX_REAL "")
# ITK's defaults: (covariant) vectors of a real type are wrapped when the type is.
set(WRAP_ITK_VECTOR_REAL "")
set(WRAP_ITK_COV_VECTOR_REAL "")
foreach(_t ${WRAP_ITK_REAL})
  list(APPEND WRAP_ITK_VECTOR_REAL "V${_t}")
  list(APPEND WRAP_ITK_COV_VECTOR_REAL "CV${_t}")
endforeach()
set(WRAP_ITK_VECTOR ${WRAP_ITK_VECTOR_REAL} ${WRAP_ITK_COV_VECTOR_REAL})
set(WRAP_ITK_ALL_TYPES ${WRAP_ITK_SCALAR} ${WRAP_ITK_VECTOR})
foreach(_t F D)
  if(_t STREQUAL "F")
    set(_name float)
  else()
    set(_name double)
  endif()
  if(_t IN_LIST WRAP_ITK_REAL)
    set(ITK_WRAP_${_name} ON)
    set(ITK_WRAP_vector_${_name} ON)
    set(ITK_WRAP_covariant_vector_${_name} ON)
  else()
    set(ITK_WRAP_${_name} OFF)
    set(ITK_WRAP_vector_${_name} OFF)
    set(ITK_WRAP_covariant_vector_${_name} OFF)
  endif()
endforeach()
set(WRAPPER_DEFAULT_INCLUDE itkCommand.h)

#--------------------------------------------------------------------------
# Type mangling variables: ITKM_<x> (the name suffix) and ITKT_<x> (the C++ type).
#--------------------------------------------------------------------------
macro(_tsw_type mangled cxx)
  set(ITKM_${mangled} "${mangled}")
  set(ITKT_${mangled} "${cxx}")
endmacro()

_tsw_type(B "bool")
_tsw_type(UC "unsigned char")
_tsw_type(US "unsigned short")
_tsw_type(UI "unsigned int")
_tsw_type(UL "unsigned long")
_tsw_type(ULL "unsigned long long")
_tsw_type(SC "signed char")
_tsw_type(SS "signed short")
_tsw_type(SI "signed int")
_tsw_type(SL "signed long")
_tsw_type(SLL "signed long long")
_tsw_type(F "float")
_tsw_type(D "double")
_tsw_type(LD "long double")
# itk::IdentifierType on Linux and macOS.
set(ITKM_IT "UL")
set(ITKT_IT "unsigned long")

foreach(_n ${ITK_WRAP_IMAGE_DIMS_INCREMENTED})
  foreach(_t F D)
    _tsw_type(CV${_t}${_n} "itk::CovariantVector< ${ITKT_${_t}},${_n} >")
    _tsw_type(V${_t}${_n} "itk::Vector< ${ITKT_${_t}},${_n} >")
    _tsw_type(P${_t}${_n} "itk::Point< ${ITKT_${_t}},${_n} >")
  endforeach()
endforeach()

# Images: the selected scalar types plus those ITK always adds (double, uchar, ulong, bool).
set(_tsw_image_types ${WRAP_ITK_SCALAR} D UC UL B)
list(REMOVE_DUPLICATES _tsw_image_types)
foreach(_d ${ITK_WRAP_IMAGE_DIMS})
  foreach(_t ${_tsw_image_types})
    _tsw_type(I${_t}${_d} "itk::Image< ${ITKT_${_t}},${_d} >")
  endforeach()
  # Images of (covariant) vectors: the selected ones, plus double covariant vectors, which ITK always adds.
  set(_tsw_vector_pixel_types ${WRAP_ITK_VECTOR} CVD)
  list(REMOVE_DUPLICATES _tsw_vector_pixel_types)
  foreach(_t ${_tsw_vector_pixel_types})
    foreach(_n ${ITK_WRAP_VECTOR_COMPONENTS})
      _tsw_type(I${_t}${_n}${_d} "itk::Image< ${ITKT_${_t}${_n}},${_d} >")
    endforeach()
  endforeach()
endforeach()

#--------------------------------------------------------------------------
# ITK's utility macros (CMakeUtilityFunctions.cmake).
#--------------------------------------------------------------------------
macro(UNIQUE var_name list)
  set(${var_name} ${list})
  if(${var_name})
    list(REMOVE_DUPLICATES ${var_name})
  endif()
endmacro()

macro(INTERSECTION var_name list1 list2)
  set(_tsw_intersection "")
  set(_tsw_list2 ${list2})
  foreach(_tsw_item ${list1})
    if("${_tsw_item}" IN_LIST _tsw_list2)
      list(APPEND _tsw_intersection "${_tsw_item}")
    endif()
  endforeach()
  set(${var_name} ${_tsw_intersection})
  unset(_tsw_intersection)
  unset(_tsw_list2)
  unset(_tsw_item)
endmacro()

macro(INCREMENT var_name input)
  math(EXPR ${var_name} "${input} + 1")
endmacro()

macro(DECREMENT var_name input)
  math(EXPR ${var_name} "${input} - 1")
endmacro()

#--------------------------------------------------------------------------
# Recording. Each wrapped type is one entry of the global property TSW_RECORDS:
#   <submodule>|<c++ class>|<swig name>|<wrap method>|<template arguments>
#--------------------------------------------------------------------------
# Stops with a message; the message also goes to <TSW_OUTPUT>.error, for the caller to show in the build.
function(_tsw_error)
  string(CONCAT text ${ARGV})
  if(TSW_CURRENT_WRAP_FILE)
    get_filename_component(where "${TSW_CURRENT_WRAP_FILE}" NAME)
    set(text "${where}: ${text}")
  endif()
  file(WRITE "${TSW_OUTPUT}.error" "${text}")
  message(FATAL_ERROR "${text}")
endfunction()

set(_tsw_valid_methods
  POINTER
  POINTER_WITH_CONST_POINTER
  POINTER_WITH_SUPERCLASS
  POINTER_WITH_2_SUPERCLASSES
  EXPLICIT_SPECIALIZATION
  POINTER_WITH_EXPLICIT_SPECIALIZATION
  ENUM
  AUTOPOINTER
  )

# Splits "A< b, c >, D" at its top-level commas; sets `empty_position` to the 1-based position of the
# first empty argument, or 0 when none is empty.
function(_tsw_find_empty_template_argument text empty_position)
  set(position 1)
  set(current "")
  set(depth 0)
  set(found 0)
  string(LENGTH "${text}" length)
  if(length GREATER 0)
    math(EXPR last "${length} - 1")
    foreach(i RANGE 0 ${last})
      string(SUBSTRING "${text}" ${i} 1 c)
      if(c STREQUAL "<" OR c STREQUAL "(")
        math(EXPR depth "${depth} + 1")
      elseif(c STREQUAL ">" OR c STREQUAL ")")
        math(EXPR depth "${depth} - 1")
      endif()
      if(c STREQUAL "," AND depth EQUAL 0)
        string(STRIP "${current}" current)
        if(current STREQUAL "" AND found EQUAL 0)
          set(found ${position})
        endif()
        math(EXPR position "${position} + 1")
        set(current "")
      else()
        string(APPEND current "${c}")
      endif()
    endforeach()
  endif()
  string(STRIP "${current}" current)
  if(current STREQUAL "" AND found EQUAL 0)
    set(found ${position})
  endif()
  set(${empty_position} ${found} PARENT_SCOPE)
endfunction()

function(_tsw_record swig_name template_arguments)
  if(NOT DEFINED WRAPPER_CLASS OR WRAPPER_CLASS STREQUAL "")
    _tsw_error("a template is declared outside itk_wrap_class() ... itk_end_wrap_class()")
  endif()
  if(NOT swig_name MATCHES "^[0-9A-Za-z_]+$")
    _tsw_error("the wrapped name '${swig_name}' of ${WRAPPER_CLASS} has characters ITK does not accept")
  endif()
  if(NOT template_arguments STREQUAL "")
    # An undefined ITKT_ variable expands to nothing and leaves an empty argument behind.
    _tsw_find_empty_template_argument("${template_arguments}" position)
    if(NOT position EQUAL 0)
      _tsw_error("template argument ${position} of ${WRAPPER_CLASS}< ${template_arguments} > (${swig_name}) is "
                 "empty: an undefined ITKT_ variable?")
    endif()
  endif()
  if(template_arguments MATCHES "[|;]")
    _tsw_error("template arguments of ${swig_name} contain '|' or ';'")
  endif()
  get_property(names GLOBAL PROPERTY TSW_SWIG_NAMES)
  if(swig_name IN_LIST names)
    _tsw_error("${swig_name} is declared twice")
  endif()
  set_property(GLOBAL APPEND PROPERTY TSW_SWIG_NAMES "${swig_name}")
  set_property(GLOBAL APPEND PROPERTY TSW_RECORDS
    "${TSW_CURRENT_SUBMODULE}|${WRAPPER_CLASS}|${swig_name}|${WRAPPER_WRAP_METHOD}|${template_arguments}")
  set_property(GLOBAL PROPERTY TSW_CLASS_HAS_TEMPLATE ON)
endfunction()

#--------------------------------------------------------------------------
# The stand-ins for ITK's wrapping macros (Wrapping/TypedefMacros.cmake).
# Macros where ITK has macros: they set WRAPPER_* variables in the .wrap scope.
#--------------------------------------------------------------------------
macro(itk_wrap_include include_file)
  get_property(_tsw_includes GLOBAL PROPERTY TSW_INCLUDES)
  if(NOT "${include_file}" IN_LIST _tsw_includes)
    set_property(GLOBAL APPEND PROPERTY TSW_INCLUDES "${include_file}")
  endif()
  unset(_tsw_includes)
endmacro()

macro(itk_wrap_named_class class swig_name)
  if(DEFINED WRAPPER_CLASS AND NOT WRAPPER_CLASS STREQUAL "")
    _tsw_error("itk_wrap_class(${class}) inside itk_wrap_class(${WRAPPER_CLASS}): missing itk_end_wrap_class()")
  endif()
  set(_tsw_extra_arguments ${ARGN})
  list(LENGTH _tsw_extra_arguments _tsw_count)
  if(_tsw_count GREATER 1)
    _tsw_error("itk_wrap_class(${class}): too many arguments")
  endif()
  set(WRAPPER_WRAP_METHOD "${_tsw_extra_arguments}")
  if(NOT WRAPPER_WRAP_METHOD STREQUAL "" AND NOT WRAPPER_WRAP_METHOD IN_LIST _tsw_valid_methods)
    _tsw_error("itk_wrap_class(${class}): invalid option '${WRAPPER_WRAP_METHOD}'; possible values are "
               "${_tsw_valid_methods}")
  endif()
  if(NOT "${class}" MATCHES "^[A-Za-z_][A-Za-z0-9_:]*$")
    _tsw_error("itk_wrap_class(): '${class}' is not a qualified C++ class name")
  endif()
  set(WRAPPER_CLASS "${class}")
  set(WRAPPER_SWIG_NAME "${swig_name}")
  set(WRAPPER_WARN_ABOUT_NO_TEMPLATE ON)
  set(WRAPPER_TEMPLATES "")
  set_property(GLOBAL PROPERTY TSW_CLASS_HAS_TEMPLATE OFF)
  unset(_tsw_extra_arguments)
  unset(_tsw_count)
endmacro()

macro(itk_wrap_class class)
  if("${class}" MATCHES "::")
    string(REGEX REPLACE ".*::" "" _tsw_base_name "${class}")
    string(REGEX REPLACE "^([^:]*::)?.+" "\\1" _tsw_top_namespace "${class}")
    string(REGEX REPLACE "::" "" _tsw_top_namespace "${_tsw_top_namespace}")
    set(_tsw_swig_name "${_tsw_top_namespace}${_tsw_base_name}")
  else()
    set(_tsw_swig_name "${class}")
  endif()
  itk_wrap_named_class("${class}" "${_tsw_swig_name}" ${ARGN})
  if(WRAPPER_AUTO_INCLUDE_HEADERS)
    itk_wrap_include("${_tsw_swig_name}.h")
  endif()
  unset(_tsw_base_name)
  unset(_tsw_top_namespace)
  unset(_tsw_swig_name)
endmacro()

macro(itk_end_wrap_class)
  if(NOT DEFINED WRAPPER_CLASS OR WRAPPER_CLASS STREQUAL "")
    _tsw_error("itk_end_wrap_class() without itk_wrap_class()")
  endif()
  get_property(_tsw_has_template GLOBAL PROPERTY TSW_CLASS_HAS_TEMPLATE)
  if(NOT _tsw_has_template AND WRAPPER_WARN_ABOUT_NO_TEMPLATE)
    # ITK prints the same warning and wraps nothing for the class.
    message("Warning: No template declared for ${WRAPPER_CLASS}. Perhaps you should turn on more WRAP_* options?")
  endif()
  set(WRAPPER_CLASS "")
  unset(_tsw_has_template)
endmacro()

function(itk_wrap_template name types)
  set(WRAPPER_WARN_ABOUT_NO_TEMPLATE OFF PARENT_SCOPE)
  _tsw_record("${WRAPPER_SWIG_NAME}${name}" "${types}")
endfunction()

macro(itk_wrap_simple_class class)
  itk_wrap_class("${class}" ${ARGN})
  set(WRAPPER_WARN_ABOUT_NO_TEMPLATE OFF)
  _tsw_record("${WRAPPER_SWIG_NAME}" "")
  itk_end_wrap_class()
endmacro()

macro(itk_wrap_named_simple_class class swig_name)
  itk_wrap_named_class("${class}" "${swig_name}" ${ARGN})
  set(WRAPPER_WARN_ABOUT_NO_TEMPLATE OFF)
  _tsw_record("${WRAPPER_SWIG_NAME}" "")
  itk_end_wrap_class()
endmacro()

function(itk_wrap_filter_dims var_name dimension_condition)
  if("${dimension_condition}" MATCHES "^[0-9]+\\+$")
    string(REGEX REPLACE "^([0-9]+)\\+$" "\\1" min_dim "${dimension_condition}")
    set(result "")
    foreach(d ${ITK_WRAP_IMAGE_DIMS})
      if(NOT d LESS min_dim)
        list(APPEND result ${d})
      endif()
    endforeach()
  else()
    INTERSECTION(result "${dimension_condition}" "${ITK_WRAP_IMAGE_DIMS}")
  endif()
  set(${var_name} "${result}" PARENT_SCOPE)
endfunction()

# itk_wrap_image_filter_types(<pixel type>... [<dimension condition>])
function(itk_wrap_image_filter_types)
  set(pixel_types ${ARGV})
  set(dims ${ITK_WRAP_IMAGE_DIMS})
  list(LENGTH pixel_types count)
  if(count GREATER 0)
    math(EXPR last_index "${count} - 1")
    # The condition may come as one argument "2;3", which the list has split: take every trailing number.
    list(GET pixel_types ${last_index} last)
    if(last MATCHES "^[0-9]")
      set(condition "")
      while(count GREATER 0)
        math(EXPR last_index "${count} - 1")
        list(GET pixel_types ${last_index} last)
        if(NOT last MATCHES "^[0-9]")
          break()
        endif()
        list(INSERT condition 0 "${last}")
        list(REMOVE_AT pixel_types ${last_index})
        math(EXPR count "${count} - 1")
      endwhile()
      itk_wrap_filter_dims(dims "${condition}")
    endif()
  endif()
  if(NOT pixel_types)
    _tsw_error("itk_wrap_image_filter_types() without pixel types")
  endif()

  set(vec_dims 1)
  foreach(type ${pixel_types})
    if(type IN_LIST WRAP_ITK_VECTOR)
      set(vec_dims ${ITK_WRAP_VECTOR_COMPONENTS})
    endif()
  endforeach()
  foreach(vec_dim ${vec_dims})
    foreach(d ${dims})
      set(template_params "")
      set(mangled_name "")
      set(comma "")
      foreach(type ${pixel_types})
        if(type IN_LIST WRAP_ITK_VECTOR)
          set(type "${type}${vec_dim}")
        endif()
        if(NOT DEFINED ITKT_I${type}${d})
          _tsw_error("wrapping ${WRAPPER_CLASS}: no image type for '${type}' pixels is known")
        endif()
        string(APPEND template_params "${comma}${ITKT_I${type}${d}}")
        string(APPEND mangled_name "${ITKM_I${type}${d}}")
        set(comma ", ")
      endforeach()
      itk_wrap_template("${mangled_name}" "${template_params}")
    endforeach()
  endforeach()
endfunction()

# itk_wrap_image_filter(<pixel types> <number of image parameters> [<dimension condition>])
function(itk_wrap_image_filter param_types param_count)
  foreach(param_type ${param_types})
    set(param_list "")
    foreach(i RANGE 1 ${param_count})
      list(APPEND param_list ${param_type})
    endforeach()
    itk_wrap_image_filter_types(${param_list} ${ARGN})
  endforeach()
endfunction()

# itk_wrap_image_filter_combinations(<pixel types>... [<dimension condition>])
function(itk_wrap_image_filter_combinations)
  set(arguments ${ARGV})
  set(lists "")
  set(condition "")
  set(index 0)
  while(index LESS ARGC)
    set(argument "${ARGV${index}}")
    math(EXPR index "${index} + 1")
    if(index EQUAL ARGC AND argument MATCHES "^[0-9]")
      set(condition "${argument}")
    else()
      if(argument STREQUAL "")
        return() # an empty type list: ITK wraps nothing either
      endif()
      string(REPLACE ";" "#" argument "${argument}")
      list(APPEND lists "${argument}")
    endif()
  endwhile()
  set(combinations "")
  foreach(encoded IN LISTS lists)
    string(REPLACE "#" ";" types "${encoded}")
    if(NOT combinations)
      set(combinations ${types})
    else()
      set(next "")
      foreach(prefix IN LISTS combinations)
        foreach(type IN LISTS types)
          list(APPEND next "${prefix}#${type}")
        endforeach()
      endforeach()
      set(combinations ${next})
    endif()
  endforeach()
  foreach(combination IN LISTS combinations)
    string(REPLACE "#" ";" param_list "${combination}")
    itk_wrap_image_filter_types(${param_list} ${condition})
  endforeach()
endfunction()

# ITK wrapping macros this emulation does not cover (or that belong in CMakeLists.txt, not in a .wrap
# file): say so instead of producing a wrong list.
function(_tsw_not_emulated name)
  _tsw_error("${name}() is not emulated by test/wrapping/GenerateWrapInstantiations.cmake; "
             "extend the emulation before using it in a .wrap file")
endfunction()
macro(itk_wrap_simple_type)
  _tsw_not_emulated(itk_wrap_simple_type)
endmacro()
macro(itk_wrap_one_type)
  _tsw_not_emulated(itk_wrap_one_type)
endmacro()
macro(itk_wrap_module)
  _tsw_not_emulated(itk_wrap_module)
endmacro()
macro(itk_end_wrap_module)
  _tsw_not_emulated(itk_end_wrap_module)
endmacro()
macro(itk_auto_load_submodules)
  _tsw_not_emulated(itk_auto_load_submodules)
endmacro()
macro(itk_load_submodule)
  _tsw_not_emulated(itk_load_submodule)
endmacro()

#--------------------------------------------------------------------------
# Read the .wrap files the way itk_auto_load_submodules() does.
#--------------------------------------------------------------------------
file(GLOB _tsw_wrap_files "${TSW_WRAP_DIR}/*.wrap")
list(SORT _tsw_wrap_files)
if(NOT _tsw_wrap_files)
  _tsw_error("no .wrap file in ${TSW_WRAP_DIR}")
endif()

set_property(GLOBAL PROPERTY TSW_RECORDS "")
set_property(GLOBAL PROPERTY TSW_INCLUDES "")
set_property(GLOBAL PROPERTY TSW_SWIG_NAMES "")
set(_tsw_submodules "")
foreach(TSW_CURRENT_WRAP_FILE ${_tsw_wrap_files})
  get_filename_component(TSW_CURRENT_SUBMODULE "${TSW_CURRENT_WRAP_FILE}" NAME_WE)
  list(APPEND _tsw_submodules "${TSW_CURRENT_SUBMODULE}")
  foreach(_tsw_inc ${WRAPPER_DEFAULT_INCLUDE})
    itk_wrap_include("${_tsw_inc}")
  endforeach()
  set(WRAPPER_AUTO_INCLUDE_HEADERS ON)
  set(WRAPPER_CLASS "")
  include("${TSW_CURRENT_WRAP_FILE}")
  if(NOT WRAPPER_CLASS STREQUAL "")
    _tsw_error("itk_wrap_class(${WRAPPER_CLASS}) is not closed by itk_end_wrap_class()")
  endif()
endforeach()

#--------------------------------------------------------------------------
# Write the C++ fragment.
#--------------------------------------------------------------------------
get_property(_tsw_records GLOBAL PROPERTY TSW_RECORDS)
get_property(_tsw_includes GLOBAL PROPERTY TSW_INCLUDES)
list(LENGTH _tsw_wrap_files _tsw_number_of_files)
list(LENGTH _tsw_records _tsw_number_of_records)

string(REPLACE ";" " " _tsw_dims_text "${ITK_WRAP_IMAGE_DIMS}")
string(REPLACE ";" " " _tsw_reals_text "${WRAP_ITK_REAL}")
string(REPLACE ";" " " _tsw_ints_text "${WRAP_ITK_INT}")
set(_tsw_text "// Generated by test/wrapping/GenerateWrapInstantiations.cmake from the wrapping/*.wrap files.
// Do not edit: edit the .wrap files, then re-run CMake (a build does it when a .wrap file changed).
//
// Emulated wrapping configuration: ITK_WRAP_IMAGE_DIMS = ${_tsw_dims_text}, WRAP_ITK_REAL = ${_tsw_reals_text},
// WRAP_ITK_INT = ${_tsw_ints_text}
// ${_tsw_number_of_files} .wrap files, ${_tsw_number_of_records} wrapped types.

")
foreach(_tsw_inc ${_tsw_includes})
  if(_tsw_inc MATCHES "^<.*>$")
    string(APPEND _tsw_text "#include ${_tsw_inc}\n")
  else()
    string(APPEND _tsw_text "#include \"${_tsw_inc}\"\n")
  endif()
endforeach()

set(_tsw_instantiations "")
set(_tsw_checks "")
set(_tsw_object_count 0)
set(_tsw_summary "")
set(_tsw_previous_submodule "")
foreach(_tsw_record IN LISTS _tsw_records)
  string(REPLACE "|" ";" _tsw_fields "${_tsw_record}")
  list(LENGTH _tsw_fields _tsw_field_count)
  list(GET _tsw_fields 0 _tsw_submodule)
  list(GET _tsw_fields 1 _tsw_class)
  list(GET _tsw_fields 2 _tsw_swig_name)
  list(GET _tsw_fields 3 _tsw_method)
  set(_tsw_arguments "")
  if(_tsw_field_count GREATER 4)
    list(GET _tsw_fields 4 _tsw_arguments)
  endif()
  string(REGEX REPLACE ".*::" "" _tsw_base_name "${_tsw_class}")
  if(_tsw_arguments STREQUAL "")
    set(_tsw_type "${_tsw_class}")
  else()
    set(_tsw_type "${_tsw_class}< ${_tsw_arguments} >")
  endif()
  list(APPEND _tsw_summary "${_tsw_swig_name} = ${_tsw_type}")

  if(NOT _tsw_submodule STREQUAL _tsw_previous_submodule)
    string(APPEND _tsw_instantiations "\n// ${_tsw_submodule}.wrap\n")
    set(_tsw_previous_submodule "${_tsw_submodule}")
  endif()
  string(APPEND _tsw_instantiations "// ${_tsw_swig_name}\n")
  if(_tsw_arguments STREQUAL "")
    string(APPEND _tsw_instantiations "static_assert(sizeof(${_tsw_type}) > 0, \"${_tsw_swig_name}\");\n")
  else()
    string(APPEND _tsw_instantiations "template class ${_tsw_type};\n")
  endif()
  # The extra types ITK's itk_wrap_one_type() wraps for each method.
  if(_tsw_method MATCHES "SUPERCLASS")
    string(APPEND _tsw_instantiations
      "static_assert(sizeof(${_tsw_type}::Superclass) > 0, \"${_tsw_swig_name}_Superclass\");\n"
      "static_assert(sizeof(${_tsw_type}::Superclass::Pointer) > 0, \"${_tsw_swig_name}_Superclass_Pointer\");\n")
  endif()
  if(_tsw_method MATCHES "2_SUPERCLASSES")
    string(APPEND _tsw_instantiations
      "static_assert(sizeof(${_tsw_type}::Superclass::Superclass) > 0, \"${_tsw_swig_name}_Superclass_Superclass\");\n")
  endif()
  if(_tsw_method MATCHES "CONST_POINTER")
    string(APPEND _tsw_instantiations "template class itk::SmartPointer< const ${_tsw_type} >;\n")
  endif()
  if(_tsw_method STREQUAL "AUTOPOINTER")
    string(APPEND _tsw_instantiations
      "static_assert(sizeof(${_tsw_type}::SelfAutoPointer) > 0, \"${_tsw_swig_name}_AutoPointer\");\n")
  elseif(_tsw_method MATCHES "POINTER")
    string(APPEND _tsw_instantiations "template class itk::SmartPointer< ${_tsw_type} >;\n")
    # A class wrapped with a SmartPointer is an itk::Object: one is created from the test.
    string(APPEND _tsw_checks
      "  failures += CheckWrappedObject< ${_tsw_type} >(\"${_tsw_swig_name}\", \"${_tsw_base_name}\");\n")
    math(EXPR _tsw_object_count "${_tsw_object_count} + 1")
  endif()
endforeach()

string(APPEND _tsw_text "${_tsw_instantiations}")
string(APPEND _tsw_text "
namespace tsurfaces_wrapping
{
constexpr unsigned int NumberOfWrapFiles = ${_tsw_number_of_files};
constexpr unsigned int NumberOfWrappedTypes = ${_tsw_number_of_records};
constexpr unsigned int NumberOfWrappedObjects = ${_tsw_object_count};

/** New()s one object of every class wrapped with a SmartPointer; returns the number of failures. */
inline unsigned int
CheckWrappedObjects()
{
  unsigned int failures = 0;
${_tsw_checks}  return failures;
}
} // namespace tsurfaces_wrapping
")

# Rewrite only on change, so that re-running CMake does not recompile the test.
get_filename_component(_tsw_output_dir "${TSW_OUTPUT}" DIRECTORY)
file(MAKE_DIRECTORY "${_tsw_output_dir}")
file(WRITE "${TSW_OUTPUT}.tmp" "${_tsw_text}")
configure_file("${TSW_OUTPUT}.tmp" "${TSW_OUTPUT}" COPYONLY)
file(REMOVE "${TSW_OUTPUT}.tmp")

# The summary, one wrapped type a line, for the caller to print.
foreach(_tsw_line IN LISTS _tsw_summary)
  message("  ${_tsw_line}")
endforeach()

# compare: the Loop-vs-spline harness (OpenSubdiv + Embree + libpng), a static
# library `osdm_compare` built only when OpenSubdiv and Embree are both enabled.
# Its users get OSDM_HAVE_COMPARE.
if(NOT (OSDM_WITH_OPENSUBDIV AND OSDM_WITH_EMBREE))
  return()
endif()
find_package(PNG)
if(NOT PNG_FOUND)
  message(STATUS "compare: libpng not found, osdm_compare is not built")
  return()
endif()
find_package(Threads REQUIRED)

file(GLOB OSDM_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(osdm_compare STATIC ${OSDM_COMPARE_SOURCES})
target_include_directories(osdm_compare
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(osdm_compare
  PUBLIC osdm_core
  PRIVATE OpenSubdiv::osdCPU embree PNG::PNG Threads::Threads)
target_compile_definitions(osdm_compare INTERFACE OSDM_HAVE_COMPARE=1)

# The spline (core's osdm_spline_create) is linked in when core defines it; until
# then SplineSurface reports "not in this build" at run time. Any change to a core
# source re-runs this check.
file(GLOB _osdm_core_c CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/*.c)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_osdm_core_c})
set(OSDM_COMPARE_HAVE_SPLINE OFF)
foreach(_f ${_osdm_core_c})
  file(STRINGS ${_f} _def REGEX "^osdm_status[ \t]+osdm_spline_create[ \t]*\\(")
  if(_def)
    set(OSDM_COMPARE_HAVE_SPLINE ON)
  endif()
endforeach()
if(OSDM_COMPARE_HAVE_SPLINE)
  target_compile_definitions(osdm_compare PRIVATE OSDM_COMPARE_HAVE_SPLINE=1)
else()
  message(STATUS "compare: core defines no osdm_spline_create yet; the spline side reports 'not in this build'")
endif()

# tests/swap_example: one OpenSubdiv program (swap_example.cpp) built twice, against
# OpenSubdiv and against osd_manifold (swap_example.h switches the include prefix and
# the namespace), and swap_check, which runs both on shared meshes and compares them
# with each other and with the C core.
if(NOT OSDM_WITH_OPENSUBDIV)
  return()
endif()

add_executable(swap_example_opensubdiv swap_example.cpp)
target_link_libraries(swap_example_opensubdiv PRIVATE OpenSubdiv::osdCPU)

add_executable(swap_example_osd_manifold swap_example.cpp)
target_compile_definitions(swap_example_osd_manifold PRIVATE SWAP_WITH_OSD_MANIFOLD=1)
target_link_libraries(swap_example_osd_manifold PRIVATE osd_manifold)

add_executable(swap_check swap_check.cpp)
target_link_libraries(swap_check PRIVATE osd_manifold osdm_core)

# Dev meshes of genus >= 1 (the atlas the core builds today): a torus, genus 1 and 2.
add_test(NAME swap_example
  COMMAND swap_check $<TARGET_FILE:swap_example_opensubdiv> $<TARGET_FILE:swap_example_osd_manifold>
          ${CMAKE_CURRENT_BINARY_DIR} 3
          ${PROJECT_SOURCE_DIR}/../shared/meshes/rocker_arm.off
          ${PROJECT_SOURCE_DIR}/../shared/meshes/eight.off
          ${PROJECT_SOURCE_DIR}/../shared/meshes/torus.off)

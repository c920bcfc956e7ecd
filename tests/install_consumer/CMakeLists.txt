# A separate project that uses an installed osd_manifold through find_package.
cmake_minimum_required(VERSION 3.16)
project(osdm_consumer LANGUAGES C CXX)
find_package(OsdManifold CONFIG REQUIRED)
add_executable(consumer_c consumer.c)
target_link_libraries(consumer_c PRIVATE OsdManifold::core)
add_executable(consumer_cxx consumer.cpp)
target_link_libraries(consumer_cxx PRIVATE OsdManifold::osd_manifold)
set_target_properties(consumer_c PROPERTIES LINKER_LANGUAGE CXX)

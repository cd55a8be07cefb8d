# A renderer's view of shs: found installed (find_package, the default) or built along
# (-DSHS_SOURCE_DIR=..., add_subdirectory), with the same target names either way.
# tests/install_test.cmake builds and runs it against a temporary install prefix.
cmake_minimum_required(VERSION 3.25)
project(shs_consumer LANGUAGES CXX C)
set(CMAKE_CXX_STANDARD 20)

if(SHS_SOURCE_DIR)
  set(SHS_BUILD_TESTS OFF)
  set(SHS_BUILD_BENCH OFF)
  add_subdirectory(${SHS_SOURCE_DIR} shs EXCLUDE_FROM_ALL)
else()
  find_package(shs 3 CONFIG REQUIRED)
endif()

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE shs::engine)
add_executable(consumer_static consumer.cpp)
target_link_libraries(consumer_static PRIVATE shs::engine_static)
add_executable(consumer_c consumer.c)
target_link_libraries(consumer_c PRIVATE shs::engine)

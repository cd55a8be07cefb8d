# A tool's view of shs: shs::tools from the installed package, found as a component (it needs
# OpenEXR, which the engine alone does not). tests/install_tools_test.cmake builds and runs it.
cmake_minimum_required(VERSION 3.25)
project(shs_consumer_tools LANGUAGES CXX C)
set(CMAKE_CXX_STANDARD 20)

find_package(shs 3 CONFIG REQUIRED COMPONENTS tools)

add_executable(consumer_tools consumer_tools.cpp)
target_link_libraries(consumer_tools PRIVATE shs::tools)

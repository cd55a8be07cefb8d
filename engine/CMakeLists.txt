add_library(shs_engine
  src/bake.cpp
  src/cell_integrals.cpp
  src/coefficients.cpp
  src/density.cpp
  src/basis.cpp
  src/error.cpp
  src/file.cpp
  src/image.cpp
  src/lobes.cpp
  src/quadrature.cpp
  src/plan.cpp
  src/profile.cpp
  src/project.cpp
  src/rng.cpp
  src/scene.cpp
  src/sampler.cpp
  src/sequence.cpp
  src/stats.cpp)
add_library(shs::engine ALIAS shs_engine)
target_include_directories(shs_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(shs_engine PRIVATE shs_simd TBB::tbb OpenEXR::OpenEXR Stb::Stb)

# The command line: its parser and subcommands in shs_cli, which the argument fuzzer
# (tests/fuzz) links too, and build/shs, a main() over it.
add_library(shs_cli STATIC
  cli/app.cpp
  cli/bake.cpp
  cli/common.cpp
  cli/demo.cpp
  cli/info.cpp
  cli/pdf.cpp
  cli/plan.cpp
  cli/plot.cpp
  cli/project.cpp
  cli/report.cpp
  cli/sample.cpp
  cli/scene.cpp)
target_compile_definitions(shs_cli PRIVATE SHS_VERSION="${PROJECT_VERSION}"
                                           SHS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/profiles")
target_include_directories(shs_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(shs_cli PUBLIC shs::engine CLI11::CLI11 TBB::tbb)

add_executable(shs cli/main.cpp)
target_link_libraries(shs PRIVATE shs_cli)
set_target_properties(shs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

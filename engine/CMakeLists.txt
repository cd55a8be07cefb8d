# The engine is compiled once, with hidden visibility (only SHS_API declarations are exported),
# into two libraries of the same name: libshs.so (shs::engine, for renderers) and libshs.a
# (shs::engine_static; the tests, benchmarks and the shs command link it, as they reach into
# internals the shared library does not export). Both hold the Highway kernels (simd/) and
# need neither OpenEXR nor stb: image I/O and the other tools are shs::tools (tools/).
add_library(shs_engine_objects OBJECT
  src/bake.cpp
  src/basis.cpp
  src/c_api.cpp
  src/density.cpp
  src/density_proposal.cpp
  src/density_values.cpp
  src/error.cpp
  src/file.cpp
  src/lobes.cpp
  src/names.cpp
  src/rng.cpp
  src/sampler.cpp
  src/sequence.cpp
  src/numerics/cell_integrals.cpp
  src/numerics/circle_roots.cpp
  src/numerics/circles.cpp
  src/numerics/hermite.cpp
  src/numerics/kinks.cpp
  src/numerics/panels.cpp
  src/numerics/polar.cpp
  src/numerics/positive_part.cpp
  src/numerics/quadrature.cpp
  src/numerics/trig.cpp
  src/proposal/alias_table.cpp
  src/proposal/bound_grid.cpp
  src/proposal/bound_proposal.cpp
  src/proposal/choice.cpp
  src/proposal/kernel_grid.cpp
  src/proposal/kernel_proposal.cpp
  src/proposal/padded_coefficients.cpp
  src/proposal/ring_synthesis.cpp
  src/proposal/tent_grid.cpp
  src/proposal/tent_proposal.cpp
  src/proposal/lobe_proposal.cpp
  src/replay/candidates.cpp
  src/replay/pipeline.cpp
  src/replay/sample_parallel.cpp
  src/replay/stream.cpp)
target_include_directories(shs_engine_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(shs_engine_objects PRIVATE shs_simd TBB::tbb)
set_target_properties(shs_engine_objects PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                    VISIBILITY_INLINES_HIDDEN ON)

add_library(shs_engine_shared SHARED $<TARGET_OBJECTS:shs_engine_objects> $<TARGET_OBJECTS:shs_simd>)
add_library(shs_engine STATIC $<TARGET_OBJECTS:shs_engine_objects> $<TARGET_OBJECTS:shs_simd>)
add_library(shs::engine ALIAS shs_engine_shared)
add_library(shs::engine_static ALIAS shs_engine)
set_target_properties(shs_engine_shared PROPERTIES OUTPUT_NAME shs EXPORT_NAME engine
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(shs_engine PROPERTIES OUTPUT_NAME shs EXPORT_NAME engine_static)
foreach(target shs_engine_shared shs_engine)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # Private for the shared library; a static one passes them on to whoever links it.
  target_link_libraries(${target} PRIVATE TBB::tbb hwy::hwy)
endforeach()
# In the build tree the static library also offers the kernels' headers (simd/...).
target_include_directories(shs_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

add_subdirectory(tools)

# The command line: its parser and subcommands in shs_cli, which the argument fuzzer
# (tests/fuzz) links too, and build/shs, a main() over it.
add_library(shs_cli STATIC
  cli/app.cpp
  cli/bake.cpp
  cli/bake_options.cpp
  cli/common.cpp
  cli/demo.cpp
  cli/info.cpp
  cli/pdf.cpp
  cli/plan.cpp
  cli/plot.cpp
  cli/project.cpp
  cli/report.cpp
  cli/sample.cpp
  cli/sample_options.cpp
  cli/scene.cpp)
target_compile_definitions(shs_cli PRIVATE SHS_VERSION="${PROJECT_VERSION}"
                                           SHS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/profiles")
target_include_directories(shs_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(shs_cli PUBLIC shs::tools CLI11::CLI11 TBB::tbb)

add_executable(shs cli/main.cpp)
target_link_libraries(shs PRIVATE shs_cli)
set_target_properties(shs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# shs-mpi: shs sample and shs bake across MPI ranks (Open MPI from Debian, libopenmpi-dev).
# The engine never links MPI; only this driver does.
find_package(MPI COMPONENTS C)
option(SHS_MPI "Build shs-mpi (needs MPI)" ${MPI_C_FOUND})
if(SHS_MPI)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "SHS_MPI is on but no MPI was found (apt-get install libopenmpi-dev)")
  endif()
  add_executable(shs-mpi mpi/main.cpp mpi/world.cpp mpi/sample.cpp mpi/bake.cpp)
  # OMPI_SKIP_MPICXX: the C API from C++, without Open MPI's deprecated C++ bindings.
  target_compile_definitions(shs-mpi PRIVATE SHS_VERSION="${PROJECT_VERSION}" OMPI_SKIP_MPICXX
                                             MPICH_SKIP_MPICXX)
  target_link_libraries(shs-mpi PRIVATE shs_cli MPI::MPI_C)
  set_target_properties(shs-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The Python module (engine/python). Debian's interpreter first: apt installs pybind11, numpy
# and pytest for /usr/bin/python3, and a python3 earlier on PATH (pyenv, a venv) may lack them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(shs_python_found ON)
else()
  set(shs_python_found OFF)
endif()
option(SHS_PYTHON "Build the Python module shs (needs Python 3 and pybind11)" ${shs_python_found})
if(SHS_PYTHON)
  if(NOT shs_python_found)
    message(FATAL_ERROR "SHS_PYTHON is on but Python 3 or pybind11 was not found "
                        "(apt-get install python3-dev pybind11-dev)")
  endif()
  add_subdirectory(python)
endif()

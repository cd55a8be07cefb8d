# shs::tools: what the shs command, the benchmarks and the tests build on the engine, and a
# renderer that only samples does not need: images (OpenEXR, Radiance .hdr, PNG through stb)
# and their projection onto SH, scenes, plans, profiles, proposal costs, coefficient files and
# the chi-square test. A static library over shs::engine_static; it alone links OpenEXR and stb.
add_library(shs_tools STATIC
  src/coefficients.cpp
  src/image.cpp
  src/plan.cpp
  src/profile.cpp
  src/project.cpp
  src/proposal_costs.cpp
  src/scene.cpp
  src/stats.cpp)
add_library(shs::tools ALIAS shs_tools)
set_target_properties(shs_tools PROPERTIES EXPORT_NAME tools CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(shs_tools
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  # The engine's private headers: argument checks, the .shseq checksum, quadrature, cell
  # integrals.
  PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
# stb has no CMake package: installed, it is the plain -lstb.
target_link_libraries(shs_tools PUBLIC shs::engine_static
                      PRIVATE OpenEXR::OpenEXR $<BUILD_INTERFACE:Stb::Stb> $<INSTALL_INTERFACE:stb>)

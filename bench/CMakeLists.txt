# Google Benchmark programs: speed is measured here, never asserted in ctest.
function(shs_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE shs::engine_static benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

# The peers a renderer would choose instead, from their published descriptions, and the
# kernel-mixture alternatives the proposal benchmarks measure (peers/kernel_mixture.h).
add_library(shs_peers STATIC peers/naive.cpp peers/method.cpp peers/tabulated.cpp peers/bilinear.cpp
            peers/hierarchical.cpp peers/rejection.cpp peers/densities.cpp
            peers/kernel_mixture.cpp)
target_include_directories(shs_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The engine's Gauss-Legendre rule (engine/src/numerics/quadrature.h) for the quadtree's tables, and its
# kernel math (engine/src/proposal/kernel_grid.h), which peers/kernel_mixture.h passes on.
target_include_directories(shs_peers PUBLIC ${PROJECT_SOURCE_DIR}/engine/src)
# shs::tools for the chi-square test's grid and expected counts (shs/stats.h).
target_link_libraries(shs_peers PUBLIC shs::tools)

shs_add_bench(basis_bench basis_bench.cpp)
shs_add_bench(sample_bench sample_bench.cpp)
target_link_libraries(sample_bench PRIVATE shs_peers)
shs_add_bench(rng_bench rng_bench.cpp)
shs_add_bench(pdf_bench pdf_bench.cpp)
shs_add_bench(trade_bench trade_bench.cpp)
target_link_libraries(trade_bench PRIVATE shs_peers)
shs_add_bench(scene_bench scene_bench.cpp)
target_link_libraries(scene_bench PRIVATE shs_peers shs::tools)
shs_add_bench(trade_accuracy trade_accuracy.cpp)
target_link_libraries(trade_accuracy PRIVATE shs_peers shs::tools)
# Exact mode's acceptance with signed lobes against kernel mixtures.
shs_add_bench(proposal_acceptance proposal_acceptance.cpp)
target_link_libraries(proposal_acceptance PRIVATE shs_peers)
# The bound proposal's cells against its acceptance, squeeze and setup.
shs_add_bench(bound_cells bound_cells.cpp)
target_link_libraries(bound_cells PRIVATE shs_peers)
shs_add_bench(proposal_bench proposal_bench.cpp proposal_calibrate.cpp)
target_link_libraries(proposal_bench PRIVATE shs_peers)

# A batch renderer over a real environment map: what each sampler's variance costs in pixels.
add_executable(render render/render.cpp render/renderer.cpp render/frame.cpp render/scene.cpp
                      render/tile_pools.cpp)
target_link_libraries(render PRIVATE shs_peers shs::tools CLI11::CLI11 TBB::tbb)
# The engine's parallel-for wrapper and Gauss-Legendre rule (engine/src).
target_include_directories(render PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
set_target_properties(render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Google Benchmark programs: speed is measured here, never asserted in ctest.
function(shs_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE shs::engine shs_simd benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

shs_add_bench(basis_bench basis_bench.cpp)
shs_add_bench(rng_bench rng_bench.cpp)

include(GoogleTest)

add_library(shs_test_support STATIC support.cpp)
target_link_libraries(shs_test_support PUBLIC shs::engine Boost::headers)

# Unit tests see the engine's private headers (quadrature, lobe internals) and the kernels.
function(shs_add_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  target_link_libraries(${name} PRIVATE shs_test_support shs_simd shs_engine TBB::tbb
                        GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

shs_add_test(basis_test basis_test.cpp)
shs_add_test(basis_simd_test basis_simd_test.cpp)
shs_add_test(lobes_test lobes_test.cpp)
shs_add_test(rng_test rng_test.cpp)

# The command line: exit codes and messages, one CTest test per case.
function(shs_cli_test name rc args)
  cmake_parse_arguments(PARSE_ARGV 3 CLI "" "OUT;ERR" "")
  set(defines -DSHS=$<TARGET_FILE:shs> "-DARGS=${args}" -DRC=${rc})
  if(CLI_OUT)
    list(APPEND defines "-DOUT=${CLI_OUT}")
  endif()
  if(CLI_ERR)
    list(APPEND defines "-DERR=${CLI_ERR}")
  endif()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defines} -P
           ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
endfunction()

shs_cli_test(help 0 "--help" OUT "Usage: shs .*report")
shs_cli_test(version 0 "--version" OUT "shs [0-9]+\\.[0-9]+\\.[0-9]+")
shs_cli_test(report_help 0 "report|--help" OUT "--degrees")
shs_cli_test(report_small 0 "report|--degrees|0,3|--seconds|0.001|--directions|16"
             OUT "sphere +3 .*hemisphere +3")
shs_cli_test(unknown_command 2 "bogus" ERR "^shs: error: unknown command 'bogus'")
shs_cli_test(unknown_option 2 "report|--frobnicate" ERR "^shs: error: report: .*--frobnicate")
shs_cli_test(bad_integer 2 "report|--degrees|1,x" ERR "^shs: error: report: --degrees: 'x' is not an integer")
shs_cli_test(degree_range 2 "report|--degrees|1001" ERR "^shs: error: report: --degrees: .*1001.* 0 to 1000")
shs_cli_test(bad_number 2 "report|--seconds|1e400" ERR "^shs: error: report: --seconds: '1e400' is not a finite number")
shs_cli_test(missing_value 2 "report|--seconds" ERR "^shs: error: report: --seconds: .*missing")
shs_cli_test(bad_domain 2 "report|--domain|torus" ERR "^shs: error: report: --domain: torus not in")

# The benchmark programs still run (a few iterations; their speed is not checked here).
if(SHS_BUILD_BENCH)
  foreach(bench basis_bench rng_bench)
    add_test(NAME bench.${bench}.runs
             COMMAND ${bench} --benchmark_filter=/8$ --benchmark_min_time=0.001)
  endforeach()
endif()

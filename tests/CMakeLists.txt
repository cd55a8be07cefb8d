include(GoogleTest)

add_library(shs_test_support STATIC support.cpp)
target_link_libraries(shs_test_support PUBLIC shs::engine_static Boost::headers)

# Unit tests see the engine's private headers (quadrature, lobe internals) and simd/.
function(shs_add_test name)
  add_executable(${name} ${ARGN})
  # bench/peers/densities.h: coefficient vectors shared with the benchmarks (header-only).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
                                             ${PROJECT_SOURCE_DIR}/bench)
  # shs::tools: the chi-square test most suites check samples with (shs/stats.h, sampling.h),
  # and the tools' own suites.
  target_link_libraries(${name} PRIVATE shs_test_support shs::engine_static shs::tools hwy::hwy
                        TBB::tbb GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

shs_add_test(basis_test basis_test.cpp)
shs_add_test(basis_simd_test basis_simd_test.cpp)
shs_add_test(directions_simd_test directions_simd_test.cpp)
shs_add_test(series_simd_test series_simd_test.cpp)
shs_add_test(hash_simd_test hash_simd_test.cpp)
shs_add_test(lobe_simd_test lobe_simd_test.cpp)
shs_add_test(rows_simd_test rows_simd_test.cpp)
shs_add_test(alias_simd_test alias_simd_test.cpp)
shs_add_test(skips_simd_test skips_simd_test.cpp)
shs_add_test(targets_simd_test targets_simd_test.cpp)
shs_add_test(tent_simd_test tent_simd_test.cpp)
shs_add_test(lobes_test lobes_test.cpp)
shs_add_test(rng_test rng_test.cpp)
shs_add_test(stats_test stats_test.cpp)
shs_add_test(sequence_test sequence_test.cpp)
target_compile_definitions(sequence_test PRIVATE SHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shs_add_test(sampler_test sampler_test.cpp)
shs_add_test(c_api_cxx_test c_api_cxx_test.cpp)
# The Z+ integrator's pieces (engine/src/numerics), each against closed forms.
shs_add_test(numerics_test numerics_test.cpp)
shs_add_test(stream_test stream_test.cpp)
# The streams through the shs command (the README's workflow, then shs sample).
shs_add_test(cli_stream_test cli_stream_test.cpp)
target_compile_definitions(cli_stream_test PRIVATE SHS_BINARY="$<TARGET_FILE:shs>")
add_dependencies(cli_stream_test shs)
# The csv lines of shs sample and shs-mpi sample (shs_cli).
shs_add_test(format_test format_test.cpp)
target_link_libraries(format_test PRIVATE shs_cli)
# The cost model through the shs command (SHS_PROPOSAL_COSTS).
shs_add_test(cli_costs_test cli_costs_test.cpp)
target_compile_definitions(cli_costs_test PRIVATE SHS_BINARY="$<TARGET_FILE:shs>")
add_dependencies(cli_costs_test shs)
shs_add_test(kernel_sampler_test kernel_sampler_test.cpp)
shs_add_test(density_test density_test.cpp)
shs_add_test(tent_test tent_test.cpp)
shs_add_test(proposal_test proposal_test.cpp)
shs_add_test(density_integral_test density_integral_test.cpp)
shs_add_test(extremes_test extremes_test.cpp)
shs_add_test(stress_test stress_test.cpp)
shs_add_test(scene_test scene_test.cpp)
shs_add_test(plan_test plan_test.cpp)
shs_add_test(profile_test profile_test.cpp)
target_compile_definitions(profile_test PRIVATE SHS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/profiles")
shs_add_test(project_test project_test.cpp)
target_link_libraries(project_test PRIVATE OpenEXR::OpenEXR Stb::Stb)
if(SHS_BUILD_BENCH)
  shs_add_test(peers_test peers_test.cpp)
  target_link_libraries(peers_test PRIVATE shs_peers)
  shs_add_test(kernel_proposal_test kernel_proposal_test.cpp)
  target_link_libraries(kernel_proposal_test PRIVATE shs_peers)
  shs_add_test(bound_test bound_test.cpp)
  target_link_libraries(bound_test PRIVATE shs_peers)
endif()

# The command line: exit codes, messages and files left behind, one CTest test per case.
function(shs_cli_test name rc args)
  cmake_parse_arguments(PARSE_ARGV 3 CLI "" "OUT;ERR;FILE;FILE_MATCH;NOFILE;FIXTURE;NEEDS" "")
  set(defines -DSHS=$<TARGET_FILE:shs> "-DARGS=${args}" -DRC=${rc})
  foreach(key OUT ERR FILE FILE_MATCH NOFILE)
    if(DEFINED CLI_${key})
      list(APPEND defines "-D${key}=${CLI_${key}}")
    endif()
  endforeach()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defines} -P
           ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
  if(CLI_FIXTURE)
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_SETUP ${CLI_FIXTURE})
  endif()
  if(CLI_NEEDS)
    set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED ${CLI_NEEDS})
  endif()
endfunction()

set(cli ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${cli})
file(WRITE ${cli}/coeffs.txt "# degree 2, negative in places\n0.5, 0.1 -0.2 0.3\n0 0 0 0.1 0\n")
file(WRITE ${cli}/bad_coeffs.txt "0.5 0.1 nan 0.3\n")
file(WRITE ${cli}/dirs.csv "x,y,z\n0,0,1\n1,0,0\n")

shs_cli_test(help 0 "--help" OUT "Usage: shs .*demo.*bake.*sample")
shs_cli_test(version 0 "--version" OUT "shs [0-9]+\\.[0-9]+\\.[0-9]+")
# Pools big enough not to wrap: reused samples are not independent, and the chi-square sees it
# (2^14 candidates wrap 8 times here and gave p = 0.005 or 0.19 by the order of the draws).
shs_cli_test(demo_small 0 "demo|--candidates-log2|15|--samples-log2|14"
             OUT "All as expected")
shs_cli_test(report_help 0 "report|--help" OUT "--degrees")
shs_cli_test(report_small 0 "report|--degrees|0,3|--seconds|0.001|--directions|16"
             OUT "sphere +3 .*hemisphere +3")
shs_cli_test(bake 0 "bake|--domain|sphere|--degree|2|--candidates|20000|--out|${cli}/set.shseq"
             ERR "bake: 17 lobes" FIXTURE baked)
shs_cli_test(info 0 "info|${cli}/set.shseq" OUT "sphere, degree 2, generator counter" NEEDS baked)
shs_cli_test(sample 0 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--out|${cli}/s.csv"
             ERR "sample: 50 samples" FILE ${cli}/s.csv FILE_MATCH "^x,y,z,pdf\n[-0-9.e]+,[-0-9.e]+," NEEDS baked)
shs_cli_test(sample_f32 0 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--format|f32|--mode|mixture|--out|${cli}/s.f32"
             NEEDS baked)
shs_cli_test(pdf 0 "pdf|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--dirs|${cli}/dirs.csv|--out|${cli}/p.csv"
             FILE ${cli}/p.csv FILE_MATCH "^x,y,z,pdf\n0,0,1,[0-9.e-]+\n1,0,0," NEEDS baked)
shs_cli_test(unknown_command 2 "bogus" ERR "^shs: error: unknown command 'bogus'")
shs_cli_test(unknown_option 2 "report|--frobnicate" ERR "^shs: error: report: .*--frobnicate")
shs_cli_test(bad_integer 2 "report|--degrees|1,x" ERR "^shs: error: report: --degrees: 'x' is not an integer")
shs_cli_test(degree_range 2 "report|--degrees|1001" ERR "^shs: error: report: --degrees: .*1001.* 0 to 1000")
shs_cli_test(bad_number 2 "report|--seconds|1e400" ERR "^shs: error: report: --seconds: '1e400' is not a finite number")
shs_cli_test(missing_value 2 "report|--seconds" ERR "^shs: error: report: --seconds: .*missing")
shs_cli_test(bad_domain 2 "report|--domain|torus" ERR "^shs: error: report: --domain: torus not in")
shs_cli_test(bake_needs_out 2 "bake|--domain|sphere|--degree|2|--candidates|10" ERR "--out is required")
shs_cli_test(bake_bad_lobes 2 "bake|--domain|sphere|--degree|2|--candidates|10|--lobes|3:0|--out|${cli}/x.shseq"
             ERR "^shs: error: bake: --lobes: .*band 3" NOFILE ${cli}/x.shseq)
shs_cli_test(bake_bad_generator 2 "bake|--domain|sphere|--degree|2|--candidates|10|--generator|mt|--out|${cli}/x.shseq"
             ERR "--generator" NOFILE ${cli}/x.shseq)
shs_cli_test(sample_bad_coeffs 1 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/bad_coeffs.txt|--count|5|--out|${cli}/bad.csv"
             ERR "^shs: error: sample: .*bad_coeffs.txt:1: 'nan' is not a finite number" NOFILE ${cli}/bad.csv NEEDS baked)
shs_cli_test(sample_wrong_degree 1 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/dirs.csv|--count|5|--out|${cli}/bad.csv"
             ERR "^shs: error: sample: " NOFILE ${cli}/bad.csv NEEDS baked)
shs_cli_test(sample_foreign_set 1 "sample|--sequences|${cli}/coeffs.txt|--coeffs|${cli}/coeffs.txt|--count|5|--out|${cli}/bad.csv"
             ERR "bad magic" NOFILE ${cli}/bad.csv)
shs_cli_test(sample_missing_set 1 "sample|--sequences|${cli}/none.shseq|--coeffs|${cli}/coeffs.txt|--count|5|--out|${cli}/bad.csv"
             ERR "cannot open" NOFILE ${cli}/bad.csv)
shs_cli_test(sample_bad_mode 2 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|5|--mode|best|--out|${cli}/bad.csv"
             ERR "--mode" NOFILE ${cli}/bad.csv NEEDS baked)
# Partitions of one stream (shs/sampler.h): a share of every pool each; I/N checked.
shs_cli_test(sample_partition 0 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--partition|3/4|--out|${cli}/part.csv"
             ERR "sample: 50 samples" FILE ${cli}/part.csv FILE_MATCH "^x,y,z,pdf\n" NEEDS baked)
shs_cli_test(sample_bad_partition 2 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|5|--partition|4/4|--out|${cli}/bad.csv"
             ERR "^shs: error: sample: --partition: '4/4': the index I must be below N" NOFILE ${cli}/bad.csv NEEDS baked)
shs_cli_test(sample_partition_not_a_pair 2 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|5|--partition|-1/4|--out|${cli}/bad.csv"
             ERR "--partition: '-1/4' is not I/N" NOFILE ${cli}/bad.csv NEEDS baked)
shs_cli_test(sample_unwritable 1 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|5|--out|/nonexistent-dir/s.csv"
             ERR "cannot create" NEEDS baked)
# Found by fuzz_cli: choice options built from a temporary map read it after it was gone.
shs_cli_test(plan_mode_exact 0 "plan|--scene|${cli}/s.shscene|--mode|exact|--out|${cli}/exact.plan"
             OUT "lobes drawn" NEEDS scened)
shs_cli_test(project_channel 0 "project|/usr/share/blender/datafiles/studiolights/world/forest.exr|--degree|1|--channel|r|--out|${cli}/forest_r.txt"
             OUT "r of .*forest.exr")
shs_cli_test(pdf_paper 2 "pdf|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--dirs|${cli}/dirs.csv|--mode|paper|--out|${cli}/bad.csv"
             ERR "^shs: error: pdf: --mode paper" NOFILE ${cli}/bad.csv NEEDS baked)

# Scenes and plans: join vectors into a scene, plan a bake from it, bake the plan.
file(WRITE ${cli}/v1.txt "1 0.3 0.2 -0.1 0 0 0 0 0.05\n")
file(WRITE ${cli}/v2.txt "1 -0.2 0.1 0.1 0 0 0 0 0\n")
shs_cli_test(scene 0 "scene|${cli}/v1.txt|${cli}/v2.txt|--out|${cli}/s.shscene"
             ERR "scene: 2 vectors of degree 2" FIXTURE scened)
shs_cli_test(scene_mixed_degrees 1 "scene|${cli}/v1.txt|${cli}/coeffs.txt|${cli}/dirs.csv|--out|${cli}/bad.shscene"
             ERR "^shs: error: scene: " NOFILE ${cli}/bad.shscene)
shs_cli_test(plan 0 "plan|--scene|${cli}/s.shscene|--budget-bytes|20000|--samples-per-vector|100|--proposal|lobes|--out|${cli}/s.plan"
             OUT "lobes drawn: 7 of 17" FILE ${cli}/s.plan FILE_MATCH "^shs-plan 1\n" NEEDS scened
             FIXTURE planned)
# The tent's vectors are planned on Y_0^0+ alone; auto (the default) keeps these degree-2
# vectors on their lobes, which draw faster than the tent at low degree.
shs_cli_test(plan_tent 0 "plan|--scene|${cli}/s.shscene|--proposal|tent|--out|${cli}/s3.plan"
             OUT "tent: 2 vectors planned for the tent.*lobes drawn: 1 of 17" FILE ${cli}/s3.plan
             FILE_MATCH "proposal tent\ntent_vectors 2\n" NEEDS scened)
shs_cli_test(plan_auto 0 "plan|--scene|${cli}/s.shscene|--samples-per-vector|1000|--out|${cli}/s4.plan"
             OUT "lobes drawn: 7 of 17" FILE ${cli}/s4.plan
             FILE_MATCH "proposal auto\ntent_vectors 0\n" NEEDS scened)
shs_cli_test(plan_tent_exact 1 "plan|--scene|${cli}/s.shscene|--mode|exact|--proposal|tent|--out|${cli}/bad.plan"
             ERR "shs: error: plan: MakePlan: the tent proposal is for mixture mode" NOFILE ${cli}/bad.plan NEEDS scened)
shs_cli_test(plan_per_lobe 0 "plan|--scene|${cli}/s.shscene|--per-lobe|--proposal|lobes|--out|${cli}/s2.plan"
             OUT "Y_2\\^2\\+ +[0-9.e+]+ +[0-9]+ +[0-9.e+]+ +[0-9.e+-]+ +[0-9.e+]+" NEEDS scened)
shs_cli_test(plan_not_a_scene 1 "plan|--scene|${cli}/coeffs.txt|--out|${cli}/bad.plan"
             ERR "neither a binary scene nor a text one" NOFILE ${cli}/bad.plan)
shs_cli_test(bake_plan 0 "bake|--plan|${cli}/s.plan|--out|${cli}/planned.shseq"
             ERR "bake: 7 lobes" NEEDS planned)
shs_cli_test(bake_plan_and_degree 2 "bake|--plan|${cli}/s.plan|--degree|3|--out|${cli}/bad.shseq"
             ERR "--degree comes from --plan" NOFILE ${cli}/bad.shseq NEEDS planned)
shs_cli_test(bake_without_degree 2 "bake|--domain|sphere|--candidates|10|--out|${cli}/bad.shseq"
             ERR "--degree is required without --plan" NOFILE ${cli}/bad.shseq)

# The kernel-mixture proposal: baked as one more lobe, chosen by --proposal.
shs_cli_test(bake_kernel 0 "bake|--domain|sphere|--degree|2|--candidates|20000|--kernel-candidates|200000|--out|${cli}/kset.shseq"
             ERR "bake: 18 lobes" FIXTURE kbaked)
shs_cli_test(sample_kernels 0 "sample|--sequences|${cli}/kset.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--proposal|kernels|--out|${cli}/k.csv"
             ERR "sample: 50 samples .*proposal kernels" FILE ${cli}/k.csv
             FILE_MATCH "^x,y,z,pdf\n[-0-9.e]+,[-0-9.e]+," NEEDS kbaked)
shs_cli_test(sample_auto_without_kernel 0 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--out|${cli}/a.csv"
             ERR "proposal lobes" NEEDS baked)
shs_cli_test(sample_kernels_not_baked 1 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|5|--proposal|kernels|--out|${cli}/bad.csv"
             ERR "^shs: error: sample: .*no kernel lobe" NOFILE ${cli}/bad.csv NEEDS baked)
shs_cli_test(sample_bad_proposal 2 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|5|--proposal|best|--out|${cli}/bad.csv"
             ERR "--proposal" NOFILE ${cli}/bad.csv NEEDS baked)
shs_cli_test(bake_kernel_hemisphere 1 "bake|--domain|hemisphere|--degree|2|--candidates|100|--kernel-candidates|1000|--out|${cli}/bad.shseq"
             ERR "^shs: error: bake: .*proposal kernel is for the sphere" NOFILE ${cli}/bad.shseq)
shs_cli_test(sample_pruned 0 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--prune|0.06|--out|${cli}/pruned.csv"
             ERR "sample: pruning dropped [0-9]+ lobes, [0-9.]+% of the proposal mass" FILE ${cli}/pruned.csv
             FILE_MATCH "^x,y,z,pdf\n" NEEDS baked)
shs_cli_test(sample_bad_prune 2 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--prune|1.5|--out|${cli}/bad.csv"
             ERR "--prune" NOFILE ${cli}/bad.csv NEEDS baked)

# Profiles: named knobs for bake and sample; explicit options win.
shs_cli_test(bake_profile 0 "bake|--domain|sphere|--degree|2|--profile|fast|--out|${cli}/fast.shseq"
             ERR "bake: 17 lobes" FIXTURE profiled)
shs_cli_test(info_profile 0 "info|${cli}/fast.shseq" OUT "17 lobes, 1114112 candidates" NEEDS profiled)
shs_cli_test(sample_profile 0 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--profile|exact|--mode|mixture|--out|${cli}/p.csv"
             ERR "mode mixture" NEEDS baked)
shs_cli_test(sample_bad_profile 1 "sample|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|50|--profile|nosuch|--out|${cli}/bad.csv"
             ERR "cannot read profile .*nosuch.json" NOFILE ${cli}/bad.csv NEEDS baked)

# Plots: a PNG of the density beside its samples, with their chi-square test.
shs_cli_test(plot 0 "plot|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--count|5000|--width|64|--out|${cli}/plot.png"
             OUT "plot: exact mode, 5000 samples .*p = " FILE ${cli}/plot.png FILE_MATCH "^.PNG" NEEDS baked)
# Without --count, plot draws what the pools hold without repeats (this set's are small).
shs_cli_test(plot_sized 0 "plot|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--width|64|--out|${cli}/plot_sized.png"
             ERR "plot: [0-9]+ samples, as this set's pools hold about [0-9]+ without repeats"
             FILE ${cli}/plot_sized.png FILE_MATCH "^.PNG" NEEDS baked)
shs_cli_test(plot_paper 2 "plot|--sequences|${cli}/set.shseq|--coeffs|${cli}/coeffs.txt|--mode|paper|--out|${cli}/bad.png"
             ERR "^shs: error: plot: --mode paper" NOFILE ${cli}/bad.png NEEDS baked)

# Environment maps: project a real one (Debian's blender-data), refuse what is not one.
set(world /usr/share/blender/datafiles/studiolights/world)
shs_cli_test(project 0 "project|${world}/forest.exr|--degree|4|--out|${cli}/forest.txt"
             OUT "luminance of .*forest.exr \\(1024 x 512\\) on sphere SH, degree 4: relative L2 error 0\\.[0-9]+"
             FILE ${cli}/forest.txt FILE_MATCH "^# luminance")
shs_cli_test(project_not_an_image 1 "project|${cli}/coeffs.txt|--degree|4|--out|${cli}/bad.txt"
             ERR "^shs: error: project: image .*not an OpenEXR or Radiance .hdr image" NOFILE ${cli}/bad.txt)

# The benchmark programs still run (a few iterations; their speed is not checked here).
if(SHS_BUILD_BENCH)
  foreach(bench basis_bench rng_bench sample_bench)
    add_test(NAME bench.${bench}.runs
             COMMAND ${bench} --benchmark_filter=/8$ --benchmark_min_time=0.001)
  endforeach()
  # The trade programs end to end: a few benchmarks, the quick accuracy run, then the report
  # (tables; plots too where Python has matplotlib).
  add_test(NAME bench.trade_bench.runs
           COMMAND trade_bench "--benchmark_filter=/8/16$|/8/pdf$|Scaling/sample/1$"
                   --benchmark_min_time=0.001 --threads=1
                   --benchmark_out=${cli}/trade_bench.json)
  add_test(NAME bench.scene_bench.runs
           COMMAND scene_bench --benchmark_filter=Exhaustion --benchmark_min_time=0.001)
  add_test(NAME bench.trade_accuracy.quick
           COMMAND trade_accuracy --quick --out ${cli}/trade_accuracy.json)
  # The batch renderer at 32 x 32 on a soft map (courtyard: peak 69x its mean, so standard
  # errors from sample variances hold): every estimate within 5 standard errors of the
  # reference, and engine_exact's RMSE at equal count below half of uniform's.
  add_test(NAME bench.render.quick
           COMMAND render --quick --check --threads 2 --map ${world}/courtyard.exr
                   --out-dir ${cli}/render)
  add_test(NAME bench.bound_cells.quick COMMAND bound_cells --quick --repeats 1)
  add_test(NAME bench.trade_bench.bad_threads COMMAND trade_bench --threads=0)
  set_tests_properties(bench.trade_bench.bad_threads PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(bench.trade_bench.runs bench.trade_accuracy.quick
                       PROPERTIES FIXTURES_SETUP trade)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME bench.trade_report
             COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/bench/trade_report.py
                     ${cli}/trade_bench.json ${cli}/trade_accuracy.json --out ${cli}/trade)
    set_tests_properties(bench.trade_report PROPERTIES FIXTURES_REQUIRED trade
                         PASS_REGULAR_EXPRESSION "wrote .*trade.md")
  endif()
endif()

# Ctrl-C during a bake: exit code 130 and no file, neither the output nor a temporary.
add_test(NAME cli.bake_interrupted
         COMMAND sh -c "rm -f '${cli}/big.shseq'; timeout --preserve-status -s INT 1 '$<TARGET_FILE:shs>' bake --domain sphere --degree 16 --candidates 100000000 --out '${cli}/big.shseq'; rc=$?; ls -a '${cli}' | grep -q big && exit 1; test $rc -eq 130")

# The installed package, consumed (tests/install_test.cmake). Not in instrumented builds,
# whose libraries only instrumented programs can link.
if(NOT SHS_SANITIZE AND NOT SHS_FUZZ)
  add_test(NAME install.consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test "-DGENERATOR=${CMAKE_GENERATOR}"
                   -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
endif()
# shs::tools installed and consumed (tests/install_tools_test.cmake); the engine without it.
if(NOT SHS_SANITIZE AND NOT SHS_FUZZ)
  add_test(NAME install.tools_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_tools_test
                   "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX=${CMAKE_CXX_COMPILER}
                   -DCC=${CMAKE_C_COMPILER} -DMAP=${world}/forest.exr
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_tools_test.cmake)
endif()

# The C API from C (tests/c_api_test.c, compiled as C) against the shared library.
find_package(Threads REQUIRED)
add_executable(c_api_test c_api_test.c)
target_link_libraries(c_api_test PRIVATE shs::engine Threads::Threads m)
if(SHS_SANITIZE)
  # Compiled as C, but linked by the C++ driver: the sanitizers' C++ runtime parts, which
  # libshs.so calls into, come only with it.
  set_target_properties(c_api_test PROPERTIES LINKER_LANGUAGE CXX)
endif()
add_test(NAME c_api COMMAND c_api_test ${CMAKE_CURRENT_BINARY_DIR})

# shs-mpi against shs: identical bakes and samples on 1..4 ranks (oversubscribed), and failures
# that leave one error line and no file. As root, Open MPI wants its two variables.
if(TARGET shs-mpi)
  set(mpi_environment "SHS_MPIRUN=${MPIEXEC_EXECUTABLE}" OMPI_ALLOW_RUN_AS_ROOT=1
                      OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
  foreach(part bake sample)
    add_test(NAME mpi_identity_${part}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/identity.sh $<TARGET_FILE:shs>
                     $<TARGET_FILE:shs-mpi> ${CMAKE_CURRENT_BINARY_DIR}/mpi_${part} ${part})
    set_tests_properties(mpi_identity_${part} PROPERTIES ENVIRONMENT "${mpi_environment}"
                                                         TIMEOUT 600)
  endforeach()
  add_test(NAME mpi_failure
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/failure.sh $<TARGET_FILE:shs>
                   $<TARGET_FILE:shs-mpi> ${CMAKE_CURRENT_BINARY_DIR}/mpi_failure)
  set_tests_properties(mpi_failure PROPERTIES ENVIRONMENT "${mpi_environment}" TIMEOUT 600)
endif()

# The Python module (engine/python), through pytest (Debian's python3-pytest), one CTest test
# per file; the GIL test alone, as it times two threads against one.
if(SHS_PYTHON)
  foreach(suite api chi_square gil)
    add_test(NAME python_${suite}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
    set_tests_properties(python_${suite} PROPERTIES
                         ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:shs_python>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  set_tests_properties(python_gil PROPERTIES RUN_SERIAL ON)
endif()

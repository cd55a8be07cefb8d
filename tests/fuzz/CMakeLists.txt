# libFuzzer targets (-DSHS_FUZZ=ON, Clang): one per parser of untrusted input, and one for the
# command line's argument layer. Seeds are in corpus/<target>/; run.sh runs every target:
#   tests/fuzz/run.sh BUILD_DIR SECONDS
# The engine is compiled with -fsanitize=fuzzer-no-link (top-level CMakeLists.txt); only these
# link libFuzzer's main. They see the engine's private headers for the file formats'
# checksums, so that they can reseal mutated files.
function(shs_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  target_link_libraries(${name} PRIVATE shs::engine_static ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

shs_add_fuzzer(fuzz_sequence)
shs_add_fuzzer(fuzz_coefficients shs::tools)
shs_add_fuzzer(fuzz_scene shs::tools)
shs_add_fuzzer(fuzz_plan shs::tools)
shs_add_fuzzer(fuzz_profile shs::tools)
shs_add_fuzzer(fuzz_cli shs_cli)

add_custom_target(shs_fuzzers DEPENDS fuzz_sequence fuzz_coefficients fuzz_scene fuzz_plan
                                      fuzz_profile fuzz_cli)

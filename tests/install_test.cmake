# The package as a renderer meets it: `cmake --install` into a fresh prefix, then
# tests/consumer built against it (shared, static, and from C), a C program built with
# pkg-config alone, the add_subdirectory route configured, and the installed headers and
# exported symbols inspected.
# Arguments: -DBUILD=<shs build dir> -DSOURCE=<shs source dir> -DWORK=<scratch dir>
#            -DGENERATOR=... -DCXX=... -DCC=...
function(run)
  cmake_parse_arguments(PARSE_ARGV 0 RUN "" "OUT;MATCH" "COMMAND;ENV")
  if(RUN_ENV)
    set(prefix_env ${CMAKE_COMMAND} -E env ${RUN_ENV})
  endif()
  execute_process(COMMAND ${prefix_env} ${RUN_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${RUN_COMMAND}\nfailed (${rc}):\n${out}\n${err}")
  endif()
  if(RUN_MATCH AND NOT out MATCHES "${RUN_MATCH}")
    message(FATAL_ERROR "${RUN_COMMAND}\nprinted\n${out}\nnot matching ${RUN_MATCH}")
  endif()
  if(RUN_OUT)
    set(${RUN_OUT} "${out}" PARENT_SCOPE)
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
run(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})

# Public headers stand alone: no Highway, no oneTBB.
file(GLOB headers ${prefix}/include/shs/*.h)
foreach(header ${headers})
  file(STRINGS ${header} includes REGEX "#include [<\"](hwy|tbb|oneapi)/")
  if(includes)
    message(FATAL_ERROR "${header} includes ${includes}")
  endif()
endforeach()

# The CMake package, three ways.
set(consumer ${WORK}/consumer)
run(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/consumer -B ${consumer} -G ${GENERATOR}
            -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
            -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${CC})
run(COMMAND ${CMAKE_COMMAND} --build ${consumer})
run(COMMAND ${consumer}/consumer MATCH "consumer: 1000 samples, Z\\+ [0-9.]+")
run(COMMAND ${consumer}/consumer_static MATCH "consumer: 1000 samples, Z\\+ [0-9.]+")
run(COMMAND ${consumer}/consumer_c MATCH "consumer_c: first sample")

# pkg-config alone, from C.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(pc_env PKG_CONFIG_PATH=${prefix}/lib/pkgconfig:${prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/pkgconfig)
file(GLOB_RECURSE pc_files ${prefix}/*/shs.pc)
get_filename_component(pc_dir "${pc_files}" DIRECTORY)
run(COMMAND ${PKG_CONFIG} --cflags --libs shs ENV PKG_CONFIG_PATH=${pc_dir} OUT flags)
string(STRIP "${flags}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(COMMAND ${CC} -std=c11 -Wall -Werror ${SOURCE}/tests/consumer/consumer.c ${flags}
            -o ${WORK}/consumer_pkgconfig)
get_filename_component(lib_dir "${pc_dir}" DIRECTORY)
run(COMMAND ${WORK}/consumer_pkgconfig ENV LD_LIBRARY_PATH=${lib_dir} MATCH "consumer_c: first")

# add_subdirectory gives the same target names (configured only: building it is the build).
run(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/consumer -B ${WORK}/subdirectory -G ${GENERATOR}
            -DSHS_SOURCE_DIR=${SOURCE} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${CC})

# The shared library exports the API and nothing of Highway, oneTBB or the engine's insides.
file(GLOB libraries ${lib_dir}/libshs.so.*.*)
run(COMMAND nm -DC --defined-only ${libraries} OUT symbols)
foreach(wanted "shs_sampler_sample" "shs::Sampler::Sample<float>" "shs::Density::Density"
        "typeinfo for shs::Error")
  string(FIND "${symbols}" "${wanted}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "libshs.so does not export ${wanted}")
  endif()
endforeach()
foreach(unwanted "hwy::" "tbb::" "shs::detail::" "shs::simd::" "N_AVX")
  string(FIND "${symbols}" "${unwanted}" at)
  if(NOT at EQUAL -1)
    string(REGEX MATCH "[^\n]*${unwanted}[^\n]*" line "${symbols}")
    message(FATAL_ERROR "libshs.so exports ${unwanted}: ${line}")
  endif()
endforeach()
message(STATUS "installed package: consumers built and ran")

# shs::tools as a tool built on shs meets it: `cmake --install` into a fresh prefix, then
# tests/consumer_tools built against the tools component and run on an OpenEXR map; and the
# engine alone free of images: libshs.so needs neither OpenEXR nor stb, and the package's
# engine targets name neither.
# Arguments: -DBUILD=<shs build dir> -DSOURCE=<shs source dir> -DWORK=<scratch dir>
#            -DGENERATOR=... -DCXX=... -DCC=... -DMAP=<an OpenEXR file>
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix}
                OUTPUT_QUIET COMMAND_ERROR_IS_FATAL ANY)

# The engine's side of the package and its shared library.
file(GLOB_RECURSE engine_targets ${prefix}/*/shsTargets.cmake)
file(READ "${engine_targets}" engine_text)
foreach(unwanted "OpenEXR" ":stb>")
  string(FIND "${engine_text}" "${unwanted}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${engine_targets} names ${unwanted}")
  endif()
endforeach()
file(GLOB_RECURSE libraries ${prefix}/*/libshs.so.*.*)
find_program(READELF readelf REQUIRED)
execute_process(COMMAND ${READELF} -d ${libraries} OUTPUT_VARIABLE dynamic
                COMMAND_ERROR_IS_FATAL ANY)
if(dynamic MATCHES "NEEDED[^\n]*(OpenEXR|Imath|Iex|stb)")
  message(FATAL_ERROR "libshs.so needs ${CMAKE_MATCH_1}:\n${dynamic}")
endif()

# The tools' side.
set(consumer ${WORK}/consumer_tools)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/consumer_tools -B ${consumer}
                        -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${CC}
                OUTPUT_QUIET COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${consumer} OUTPUT_QUIET
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${consumer}/consumer_tools ${MAP} OUTPUT_VARIABLE out
                COMMAND_ERROR_IS_FATAL ANY)
if(NOT out MATCHES "consumer_tools: 1024 x 512 map, c_0 [0-9.]+")
  message(FATAL_ERROR "consumer_tools printed\n${out}")
endif()
message(STATUS "installed package: shs::tools consumer built and ran; the engine needs no images")

# Runs the shs command once and checks its exit code and output.
#   cmake -DSHS=path -DARGS="a|b|c" -DRC=n [-DOUT=regex] [-DERR=regex] -P cli_test.cmake
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${SHS} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL RC)
  message(FATAL_ERROR "shs ${args}: exit code ${rc}, expected ${RC}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED OUT AND NOT out MATCHES "${OUT}")
  message(FATAL_ERROR "shs ${args}: stdout does not match '${OUT}':\n${out}")
endif()
if(DEFINED ERR AND NOT err MATCHES "${ERR}")
  message(FATAL_ERROR "shs ${args}: stderr does not match '${ERR}':\n${err}")
endif()

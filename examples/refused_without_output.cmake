# Runs PROGRAM with ARGS and `--out OUT` (cmake -DPROGRAM=... "-DARGS=a;b" -DOUT=... -DEXPECT=regex
# -P this file) and passes when the program refuses with exit status 2, says what EXPECT matches,
# and has not created OUT.
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${PROGRAM}" ${ARGS} --out "${OUT}" RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT status EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got ${status}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "the message does not match '${EXPECT}'")
endif()
if(EXISTS "${OUT}")
  message(FATAL_ERROR "the refused run created ${OUT}")
endif()

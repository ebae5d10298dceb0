# Compiles SOURCE twice: with -DHOIL_CONTROL (the missing piece supplied) it must compile, which
# shows the file is otherwise sound; without it, compilation must fail with EXPECT in the output.
separate_arguments(flags UNIX_COMMAND "${FLAGS}")
execute_process(COMMAND ${COMPILER} ${flags} -DHOIL_CONTROL -fsyntax-only ${SOURCE}
                RESULT_VARIABLE control_result OUTPUT_VARIABLE control_out ERROR_VARIABLE control_out)
if(NOT control_result EQUAL 0)
  message(FATAL_ERROR "the control build of ${SOURCE} (with the missing piece supplied) failed:\n${control_out}")
endif()
# LC_ALL=C: the compiler quotes with ASCII apostrophes, whatever the locale.
execute_process(COMMAND ${CMAKE_COMMAND} -E env LC_ALL=C ${COMPILER} ${flags} -fsyntax-only ${SOURCE}
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(result EQUAL 0)
  message(FATAL_ERROR "${SOURCE} compiled, but a type missing a concept requirement must be refused")
endif()
string(FIND "${out}" "${EXPECT}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "${SOURCE} failed to compile, but without our message \"${EXPECT}\":\n${out}")
endif()
message(STATUS "${SOURCE}: refused with \"${EXPECT}\"")

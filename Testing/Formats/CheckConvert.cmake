# Run vdrr-convert INPUT OUTPUT and require OUTPUT to be byte-identical to EXPECTED (the sample
# file in Data/Formats), so that the samples stay what the project writes.
execute_process(COMMAND ${CONVERT} ${INPUT} ${OUTPUT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vdrr-convert failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUTPUT} ${EXPECTED} RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "${OUTPUT} differs from ${EXPECTED}: regenerate the sample with vdrr-convert and say why")
endif()

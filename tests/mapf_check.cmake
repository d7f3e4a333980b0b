# `binn mapf MAP SCEN --agents K --out OUT` on the test's domain (tests/test_domain.cmake);
# fails unless binn mapf says every instance succeeded (exit 0).
include(${CMAKE_CURRENT_LIST_DIR}/test_domain.cmake)
execute_process(COMMAND ${BINN} mapf ${MAP} ${SCEN} --agents ${AGENTS} --out ${OUT} --domain ${DOMAIN} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "binn mapf exited ${rc}")
endif()

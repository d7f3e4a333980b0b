# binn view in a real browser (tests/browser/view_test.sh) on this test's own DDS domain.
# -DBINN -DROOT -DDOMAIN (the test's number) -DOUT -DMODE (live or launch).
include(${CMAKE_CURRENT_LIST_DIR}/test_domain.cmake)
execute_process(COMMAND bash ${ROOT}/tests/browser/view_test.sh ${BINN} ${ROOT} ${DOMAIN} ${OUT} ${MODE} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "binn view's browser test failed (exit ${rc}); its files: ${OUT}")
endif()

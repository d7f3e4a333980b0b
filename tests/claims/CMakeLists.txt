# The thesis' claims on the engine alone: built in every configuration, -DBINN_SERVICE=OFF too.
# Labels unit and claims: gtest_add_tests (the TEST()s read from the sources when CMake
# configures) takes a label list, which gtest_discover_tests splits into two properties.
include(GoogleTest)

# The thesis' claims (ch. 2–3) on the engine's scene driver; part of the default run.
add_executable(binn_claims_tests claims_test.cpp arm_claims_test.cpp holonomic_claims_test.cpp)
target_link_libraries(binn_claims_tests PRIVATE binn::lattice GTest::gtest_main)
binn_set_warnings(binn_claims_tests)
gtest_add_tests(TARGET binn_claims_tests TEST_LIST claims)
set_tests_properties(${claims} PROPERTIES LABELS "unit;claims")

# The thesis' ch. 6 claims on binn::control (the NN + PD controller on the two-link plant).
add_executable(binn_control_tests control_claims_test.cpp)
target_link_libraries(binn_control_tests PRIVATE binn::control GTest::gtest_main)
binn_set_warnings(binn_control_tests)
gtest_add_tests(TARGET binn_control_tests TEST_LIST control_claims)
set_tests_properties(${control_claims} PROPERTIES LABELS "unit;claims")

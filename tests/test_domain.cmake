# The DDS domain of a CMake-driven test (cmake -P): DOMAIN comes in as the test's own number
# (1..116, tests/CMakeLists.txt) and leaves as BINN_TEST_DOMAIN_BASE + that number, the base
# read from the environment when the test runs (default 0). The same rule as the C++ tests'
# tests/dds/test_domain.hpp: two suites on one host, e.g. with bases 0 and 116, never meet.
set(binn_base "$ENV{BINN_TEST_DOMAIN_BASE}")
if(binn_base STREQUAL "")
  set(binn_base 0)
endif()
if(NOT binn_base MATCHES "^[0-9]+$" OR binn_base GREATER 116)
  message(FATAL_ERROR "BINN_TEST_DOMAIN_BASE='${binn_base}': expected an integer from 0 to 116 (domain ids up to 232)")
endif()
math(EXPR DOMAIN "${binn_base} + ${DOMAIN}")

#pragma once
// DDS domain ids of the tests. Each DDS test has its own number n in 1..kTestDomains (ctest
// -j2 runs two at once); it runs on domain BINN_TEST_DOMAIN_BASE + n, the base read from the
// environment when the test runs (default 0), so that two suites on one host, e.g. with bases
// 0 and 116, never share a domain. tests/test_domain.cmake is the same rule for the CMake-
// driven tests. The numbers: binn::dds 11-22, 44, 45, launch 23-39, 46, robustness 30-43 (serial), 114-116, security 8, 9,
// the scenario library and MAPF tests 50 to 113 (tests/CMakeLists.txt).
#include <cstdio>
#include <cstdlib>
#include <string>

namespace binn_test {

constexpr int kTestDomains = 116;  ///< the tests' own numbers are 1..116
constexpr int kMaxDomain = 232;    ///< Fast DDS's highest domain id (its port arithmetic, RTPS 9.6.1.1)

inline int domain_base() {
  static const int base = [] {
    const char* e = std::getenv("BINN_TEST_DOMAIN_BASE");
    if (!e || !*e) return 0;
    char* end = nullptr;
    const long v = std::strtol(e, &end, 10);
    if (*end != '\0' || v < 0 || v > kMaxDomain - kTestDomains) {
      std::fprintf(stderr, "BINN_TEST_DOMAIN_BASE='%s': expected an integer from 0 to %d (domain ids up to %d)\n", e,
                   kMaxDomain - kTestDomains, kMaxDomain);
      std::exit(2);
    }
    return static_cast<int>(v);
  }();
  return base;
}

/// The domain id of the test numbered `n` (1..kTestDomains).
inline int test_domain(int n) { return domain_base() + n; }
/// The same, as a command-line argument.
inline std::string domain_arg(int n) { return std::to_string(test_domain(n)); }

}  // namespace binn_test

#pragma once
/// Errors and invariants of the lattice engine.

#include <stdexcept>
#include <string>

namespace binn::lattice {

/// Thrown when a parameter or an argument is outside its allowed range.
/// The message names the field and the range, e.g. "model.A = -1: must be in (0, 1e+06]".
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

[[noreturn]] void assertion_failed(const char* expr, const char* file, int line);

}  // namespace binn::lattice

/// Invariant check that stays on in every build type (tests included).
#define BINN_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::binn::lattice::assertion_failed(#expr, __FILE__, __LINE__))

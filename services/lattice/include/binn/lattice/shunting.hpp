#pragma once
/// Parameters of the Yang–Meng shunting model, eq. (2.7) / (4.1).

#include <string>

namespace binn::lattice {

/// Parameters of eq. (2.7). Defaults are the thesis' ch. 2 values (A = 10, B = D = 1,
/// μ = 1, E = 100), sub-critical on a 2-D lattice with r0 = 2 (gain 0.68).
struct ShuntingParams {
  double A{10.0};    ///< passive decay rate, > 0 (1/time unit)
  double B{1.0};     ///< upper bound of activity, > 0
  double D{1.0};     ///< lower bound of activity is −D, > 0
  double E{100.0};   ///< external input magnitude of eq. (2.4), > 0; the thesis wants E >> B
  double mu{1.0};    ///< lateral weight scale μ of eq. (2.6), > 0
  /// Accept a super-critical gain B·Σw/A >= 1 (the activity saturates to a plateau and the
  /// gradient no longer points at the target; the thesis' A = 2 example does this on purpose).
  bool allow_supercritical{false};

  /// Checks each field. @throws ParameterError naming the field and its range.
  void validate() const;
  /// Gain g = B·μ·Σ(1/d)/A of the linearised far field (ARCHITECTURE.md, "Numerical facts").
  double gain(double inverse_distance_sum) const { return B * mu * inverse_distance_sum / A; }
  /// validate(), then refuse g >= 1 unless allow_supercritical.
  /// @throws ParameterError with the gain, the neighbour count and the smallest sub-critical A.
  void validate_gain(double inverse_distance_sum, std::size_t neighbours) const;
};

}  // namespace binn::lattice

#pragma once
/// Adaptive Runge–Kutta–Fehlberg 4(5): the integrator the thesis used (ch. 2.3).
/// binn keeps it as the reference the default integrator is checked against.

#include <functional>
#include <span>
#include <vector>

namespace binn::lattice {

struct Rkf45Options {
  double rtol{1e-8};     ///< relative error per step
  double atol{1e-10};    ///< absolute error per step
  double h0{1e-4};       ///< first trial step (time units)
  double hmin{1e-12};    ///< smallest step before giving up
  double hmax{0.1};      ///< largest step
};

/// Derivative f(y) -> dy (autonomous system).
using Derivative = std::function<void(std::span<const double> y, std::span<double> dy)>;

/// Integrates dy/dt = f(y) from t0 to t1 in place. @returns the number of accepted steps.
/// @throws std::runtime_error when the step falls below hmin.
std::size_t rkf45(const Derivative& f, std::vector<double>& y, double t0, double t1,
                  const Rkf45Options& options = {});

}  // namespace binn::lattice

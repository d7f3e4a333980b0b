#include "binn/lattice/rkf45.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace binn::lattice {

std::size_t rkf45(const Derivative& f, std::vector<double>& y, double t0, double t1,
                  const Rkf45Options& o) {
  // Fehlberg's coefficients (4th-order solution, 5th-order error estimate).
  static constexpr double b21 = 1.0 / 4;
  static constexpr double b31 = 3.0 / 32, b32 = 9.0 / 32;
  static constexpr double b41 = 1932.0 / 2197, b42 = -7200.0 / 2197, b43 = 7296.0 / 2197;
  static constexpr double b51 = 439.0 / 216, b52 = -8.0, b53 = 3680.0 / 513, b54 = -845.0 / 4104;
  static constexpr double b61 = -8.0 / 27, b62 = 2.0, b63 = -3544.0 / 2565, b64 = 1859.0 / 4104,
                          b65 = -11.0 / 40;
  static constexpr double c1 = 25.0 / 216, c3 = 1408.0 / 2565, c4 = 2197.0 / 4104, c5 = -1.0 / 5;
  static constexpr double e1 = 1.0 / 360, e3 = -128.0 / 4275, e4 = -2197.0 / 75240, e5 = 1.0 / 50,
                          e6 = 2.0 / 55;
  const std::size_t n = y.size();
  std::vector<double> k1(n), k2(n), k3(n), k4(n), k5(n), k6(n), tmp(n);
  double t = t0, h = std::min(o.h0, t1 - t0);
  std::size_t accepted = 0;
  while (t < t1) {
    h = std::min(h, t1 - t);
    f(y, k1);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * b21 * k1[i];
    f(tmp, k2);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * (b31 * k1[i] + b32 * k2[i]);
    f(tmp, k3);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * (b41 * k1[i] + b42 * k2[i] + b43 * k3[i]);
    f(tmp, k4);
    for (std::size_t i = 0; i < n; ++i)
      tmp[i] = y[i] + h * (b51 * k1[i] + b52 * k2[i] + b53 * k3[i] + b54 * k4[i]);
    f(tmp, k5);
    for (std::size_t i = 0; i < n; ++i)
      tmp[i] = y[i] + h * (b61 * k1[i] + b62 * k2[i] + b63 * k3[i] + b64 * k4[i] + b65 * k5[i]);
    f(tmp, k6);
    double err = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i]);
      const double sc = o.atol + o.rtol * std::abs(y[i]);
      err = std::max(err, std::abs(e) / sc);
    }
    if (err <= 1.0) {
      for (std::size_t i = 0; i < n; ++i) y[i] += h * (c1 * k1[i] + c3 * k3[i] + c4 * k4[i] + c5 * k5[i]);
      t += h;
      ++accepted;
    }
    const double factor = err > 0.0 ? 0.84 * std::pow(1.0 / err, 0.25) : 4.0;
    h = std::min(o.hmax, h * std::clamp(factor, 0.1, 4.0));
    if (h < o.hmin && t < t1) throw std::runtime_error("rkf45: step size fell below hmin");
  }
  return accepted;
}

}  // namespace binn::lattice

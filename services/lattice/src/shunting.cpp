#include "binn/lattice/shunting.hpp"

#include <cmath>

#include <cstdio>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
void positive(const char* field, double v, double hi) {
  if (!(std::isfinite(v) && v > 0.0 && v <= hi))
    throw ParameterError(std::string("shunting.") + field + " = " + num(v) + ": must be in (0, " + num(hi) + "]");
}
}  // namespace

void ShuntingParams::validate() const {
  positive("A", A, 1e6);
  positive("B", B, 1e6);
  positive("D", D, 1e6);
  positive("E", E, 1e9);
  positive("mu", mu, 1e6);
}

void ShuntingParams::validate_gain(double inverse_distance_sum, std::size_t neighbours) const {
  validate();
  const double g = gain(inverse_distance_sum);
  if (g >= 1.0 && !allow_supercritical)
    throw ParameterError("shunting: gain B*mu*sum(1/d)/A = " + num(g) + " >= 1 with " +
                         std::to_string(neighbours) + " neighbours (A = " + num(A) + ", B = " + num(B) +
                         ", mu = " + num(mu) + "): the activity saturates to a plateau; use A > " +
                         num(B * mu * inverse_distance_sum) + " or a smaller mu, or allow super-critical gain explicitly");
}

}  // namespace binn::lattice

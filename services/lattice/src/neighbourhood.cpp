#include "binn/lattice/neighbourhood.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "binn/lattice/error.hpp"

namespace binn::lattice {

void NeighbourhoodSpec::validate() const {
  if (!(r0 > 1.0 && r0 <= 8.0))
    throw ParameterError("neighbourhood.r0 = " + std::to_string(r0) +
                         ": must be in (1, 8] (r0 <= 1 connects nothing)");
  for (int a = 0; a < kMaxAxes; ++a)
    if (!(metric[a] > 0.0 && metric[a] < r0))
      throw ParameterError("neighbourhood.metric[" + std::to_string(a) + "] = " +
                           std::to_string(metric[a]) + ": must be in (0, r0) so that the axis connects");
}

Neighbourhood::Neighbourhood(const Shape& shape, const NeighbourhoodSpec& spec) : spec_(spec) {
  spec_.validate();
  const int F = shape.axes();
  std::array<int, kMaxAxes> box{0, 0, 0};
  for (int a = 0; a < F; ++a) {
    box[a] = static_cast<int>(std::ceil(spec.r0 / spec.metric[a])) - 1;
    if (shape.axis(a).periodic && shape.size(a) <= 2 * box[a])
      throw ParameterError("lattice.axis[" + std::to_string(a) + "].size = " +
                           std::to_string(shape.size(a)) + ": a periodic axis needs more than " +
                           std::to_string(2 * box[a]) + " cells for r0 = " + std::to_string(spec.r0));
    if (!shape.axis(a).periodic) box[a] = std::min(box[a], shape.size(a) - 1);
  }
  for (int z = -box[2]; z <= box[2]; ++z)
    for (int y = -box[1]; y <= box[1]; ++y)
      for (int x = -box[0]; x <= box[0]; ++x) {
        const Cell d{x, y, z};
        double d2 = 0.0;
        for (int a = 0; a < F; ++a) d2 += (spec.metric[a] * d[a]) * (spec.metric[a] * d[a]);
        const double dist = std::sqrt(d2);
        if (!(dist > 0.0 && dist < spec.r0 - 1e-12)) continue;  // eq. (2.6): 0 < d < r0
        Offset off{d, dist, {}};
        // Every cell of the axis-aligned box spanned by 0 and d, but the two ends.
        for (int bz = std::min(0, z); bz <= std::max(0, z); ++bz)
          for (int by = std::min(0, y); by <= std::max(0, y); ++by)
            for (int bx = std::min(0, x); bx <= std::max(0, x); ++bx) {
              const Cell b{bx, by, bz};
              if (b == Cell{0, 0, 0} || b == d) continue;
              off.between.push_back(b);
            }
        offsets_.push_back(std::move(off));
        for (int a = 0; a < F; ++a) reach_[a] = std::max(reach_[a], std::abs(d[a]));
      }
  std::stable_sort(offsets_.begin(), offsets_.end(), [](const Offset& l, const Offset& r) {
    if (l.distance != r.distance) return l.distance < r.distance;
    return std::array{l.delta[2], l.delta[1], l.delta[0]} < std::array{r.delta[2], r.delta[1], r.delta[0]};
  });
  if (offsets_.empty()) throw ParameterError("neighbourhood: r0 and metric connect no cells");
  for (const auto& o : offsets_) inv_sum_ += 1.0 / o.distance;
}

void CarSpec::validate() const {
  if (!(std::isfinite(turning_radius) && turning_radius >= 1.0 && turning_radius <= 1000.0))
    throw ParameterError("car.turning_radius = " + std::to_string(turning_radius) + ": must be in [1, 1000] cells");
  if (!(std::isfinite(heading_metric) && heading_metric > 0.0))
    throw ParameterError("car.heading_metric = " + std::to_string(heading_metric) + ": must be > 0");
}

namespace {

// The cell offset nearest to the ideal end point (ex, ey) of a primitive. Turning primitives
// keep a chord at least as long as the ideal one, so the snapped step's curvature
// 2·sin(Δθ/2)/chord never exceeds Kmax.
Cell snap(double ex, double ey, double min_chord) {
  Cell best{static_cast<int>(std::lround(ex)), static_cast<int>(std::lround(ey)), 0};
  double best_err = 1e300;
  for (int ix : {static_cast<int>(std::floor(ex)), static_cast<int>(std::ceil(ex))})
    for (int iy : {static_cast<int>(std::floor(ey)), static_cast<int>(std::ceil(ey))}) {
      if (std::hypot(ix, iy) < min_chord - 1e-9) continue;
      const double err = std::hypot(ix - ex, iy - ey);
      if (err < best_err) best_err = err, best = {ix, iy, 0};
    }
  return best;
}

}  // namespace

Neighbourhood Neighbourhood::car(const Shape& shape, const CarSpec& spec) {
  spec.validate();
  if (shape.axes() != 3 || !shape.axis(2).periodic)
    throw ParameterError("car: the lattice must be x, y, heading with a periodic heading axis");
  const int n = shape.size(2);
  if (n < 4) throw ParameterError("car: at least 4 heading bins");
  const double R = spec.turning_radius, dth = 2 * std::numbers::pi / n, v0 = R * dth;
  const double chord = 2 * R * std::sin(dth / 2);
  // Forward primitives from bin k: straight, left (K = +1/R), right (K = −1/R), eq. (5.5)
  // with θ from the +x axis: x' = x + (sin θ' − sin θ)/K, y' = y − (cos θ' − cos θ)/K.
  auto forward = [&](int k, int turn) {
    const double th = k * dth;
    if (turn == 0) return snap(v0 * std::cos(th), v0 * std::sin(th), 0.0);
    const double K = turn / R, th2 = th + turn * dth;
    return snap((std::sin(th2) - std::sin(th)) / K, -(std::cos(th2) - std::cos(th)) / K, chord);
  };
  Neighbourhood nb;
  nb.car_ = spec;
  nb.spec_.corner_cutting = false;
  nb.planes_.resize(static_cast<std::size_t>(n));
  auto make = [&](Cell d, int dk, int dir, double K) {
    d[2] = dk;
    Offset o{d, std::hypot(std::hypot(d[0], d[1]), spec.heading_metric * dk), {}, dir, K};
    // The move also needs the arc's midpoint free: its nearest cell at both end headings.
    const Cell mid{static_cast<int>(std::lround(d[0] / 2.0)), static_cast<int>(std::lround(d[1] / 2.0)), 0};
    for (int m : {0, dk})
      if (Cell{mid[0], mid[1], m} != Cell{0, 0, 0} && Cell{mid[0], mid[1], m} != d) o.between.push_back({mid[0], mid[1], m});
    return o;
  };
  for (int k = 0; k < n; ++k) {
    auto& P = nb.planes_[static_cast<std::size_t>(k)];
    P.push_back(make(forward(k, 0), 0, +1, 0.0));
    P.push_back(make(forward(k, +1), +1, +1, 1 / R));
    P.push_back(make(forward(k, -1), -1, +1, -1 / R));
    // Backward: the inverses of the forward primitives that end in bin k (symmetric, eq. 5.7).
    auto neg = [](Cell c) { return Cell{-c[0], -c[1], 0}; };
    P.push_back(make(neg(forward(k, 0)), 0, -1, 0.0));
    P.push_back(make(neg(forward((k + n - 1) % n, +1)), -1, -1, 1 / R));
    P.push_back(make(neg(forward((k + 1) % n, -1)), +1, -1, -1 / R));
    double inv = 0;
    for (const auto& o : P) {
      if (o.delta[0] == 0 && o.delta[1] == 0)
        throw ParameterError("car.turning_radius = " + std::to_string(R) + ": a step of " + std::to_string(v0) +
                             " cells rounds to no move; use a larger radius or fewer heading bins");
      for (int a = 0; a < 3; ++a) nb.reach_[a] = std::max(nb.reach_[a], std::abs(o.delta[a]));
      for (const auto& b : o.between)
        for (int a = 0; a < 3; ++a) nb.reach_[a] = std::max(nb.reach_[a], std::abs(b[a]));
      inv += 1.0 / o.distance;
    }
    nb.inv_sum_ = std::max(nb.inv_sum_, inv);
  }
  return nb;
}

const Offset* connecting_offset(const Shape& shape, const Neighbourhood& nb, const Cell& from, const Cell& to) {
  if (!shape.contains(from)) return nullptr;
  for (const auto& o : nb.offsets(nb.is_car() ? from[2] : 0))
    if (shifted(shape, from, o.delta) == to) return &o;
  return nullptr;
}

}  // namespace binn::lattice

#include "binn/lattice/neighbourhood.hpp"

#include <algorithm>
#include <cmath>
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

}  // namespace binn::lattice

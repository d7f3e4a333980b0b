#pragma once
// One definition of a percentile for every report of binn (planner ratios, tick round trips,
// answer latencies, benchmarks).
#include <algorithm>
#include <cmath>
#include <vector>

namespace binn::lattice {

/// The q-quantile (q in [0, 1]; 0.5 the median, 1 the maximum) of the samples, interpolated
/// linearly between the two closest ranks (Hyndman & Fan's type 7, numpy's default); 0 for none.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * (static_cast<double>(v.size()) - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const auto j = std::min(i + 1, v.size() - 1);
  return v[i] + (v[j] - v[i]) * (pos - static_cast<double>(i));
}

}  // namespace binn::lattice

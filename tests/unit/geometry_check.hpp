#pragma once
// Independent geometry checks for the C-space tests: the separating axis theorem for two
// convex polygons (touching counts as overlap), written apart from binn::lattice's own code.

#include <algorithm>
#include <cmath>

#include "binn/lattice/cspace.hpp"

namespace binn::test {

inline bool overlap(const lattice::Polygon& a, const lattice::Polygon& b) {
  for (const lattice::Polygon* p : {&a, &b})
    for (std::size_t i = 0; i < p->v.size(); ++i) {
      const lattice::Vec2 e0 = p->v[i], e1 = p->v[(i + 1) % p->v.size()];
      const double nx = -(e1.y - e0.y), ny = e1.x - e0.x;
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& q : a.v) amin = std::min(amin, nx * q.x + ny * q.y), amax = std::max(amax, nx * q.x + ny * q.y);
      for (const auto& q : b.v) bmin = std::min(bmin, nx * q.x + ny * q.y), bmax = std::max(bmax, nx * q.x + ny * q.y);
      const double tol = 1e-12 * std::hypot(nx, ny);
      if (amax < bmin - tol || bmax < amin - tol) return false;
    }
  return true;
}

}  // namespace binn::test

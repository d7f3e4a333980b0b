#include "binn/lattice/cspace.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

}  // namespace

namespace {

// Squared distance from p to segment ab (no square root in the rasteriser's inner loop).
double segment_distance2(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = p.x - (a.x + t * dx), ey = p.y - (a.y + t * dy);
  return ex * ex + ey * ey;
}

}  // namespace

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) { return std::sqrt(segment_distance2(p, a, b)); }

bool contains(const Polygon& p, const Vec2& q, double tolerance) {
  if (p.v.size() < 3) return false;
  for (std::size_t i = 0; i < p.v.size(); ++i)
    if (cross(p.v[i], p.v[(i + 1) % p.v.size()], q) < -tolerance) return false;
  return true;
}

namespace {

// Squared distance from p to a convex counter-clockwise polygon (0 inside or on the boundary).
double distance2(const Vec2& p, const Polygon& poly) {
  const auto& v = poly.v;
  if (v.size() == 1) return (p.x - v[0].x) * (p.x - v[0].x) + (p.y - v[0].y) * (p.y - v[0].y);
  if (v.size() == 2) return segment_distance2(p, v[0], v[1]);
  // Edge i runs from v[i] to v[i + 1], the last back to v[0] (no %). Outside, the nearest
  // boundary point lies on an edge that p is strictly outside of (at a vertex: on one of its
  // two edges), so only those edges are measured: typically 1–3 of them, a division each.
  const std::size_t n = v.size();
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& b = v[i + 1 < n ? i + 1 : 0];
    if (cross(v[i], b, p) < 0) d = std::min(d, segment_distance2(p, v[i], b));
  }
  return d == std::numeric_limits<double>::infinity() ? 0.0 : d;  // outside no edge: inside or on the boundary
}

}  // namespace

Polygon rectangle(double x0, double y0, double x1, double y1) {
  return convex_hull({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

Polygon cell_square(int i, int j, double cx, double cy) {
  return rectangle((i - 0.5) * cx, (j - 0.5) * cy, (i + 0.5) * cx, (j + 0.5) * cy);
}

Polygon placed(const Polygon& p, double x, double y, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Polygon out;
  for (const auto& q : p.v) out.v.push_back({x + c * q.x - s * q.y, y + s * q.x + c * q.y});
  return out;
}

// Minkowski sum of two convex counter-clockwise polygons (>= 3 vertices each, no collinear
// vertices, as convex_hull() gives): their edges merged by angle from the lowest vertices,
// O(n + m), parallel edges joined. The same polygon as the hull of all pairwise sums.
Polygon minkowski_sum(const Polygon& a, const Polygon& b) {
  auto lowest = [](const std::vector<Vec2>& v) {
    std::size_t l = 0;
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i].y < v[l].y || (v[i].y == v[l].y && v[i].x < v[l].x)) l = i;
    return l;
  };
  const std::size_t na = a.v.size(), nb = b.v.size(), la = lowest(a.v), lb = lowest(b.v);
  auto wrap = [](std::size_t k, std::size_t n) {  // k < 3n; no integer division
    while (k >= n) k -= n;
    return k;
  };
  auto A = [&](std::size_t i) { return a.v[wrap(la + i, na)]; };
  auto B = [&](std::size_t j) { return b.v[wrap(lb + j, nb)]; };
  Polygon out;
  out.v.reserve(na + nb);
  std::size_t i = 0, j = 0;
  while (i < na || j < nb) {
    out.v.push_back({A(i).x + B(j).x, A(i).y + B(j).y});
    const Vec2 ea{A(i + 1).x - A(i).x, A(i + 1).y - A(i).y}, eb{B(j + 1).x - B(j).x, B(j + 1).y - B(j).y};
    const double c = ea.x * eb.y - ea.y * eb.x;
    const bool ai = i < na, bj = j < nb;
    if (c >= 0 && ai) ++i;
    if (c <= 0 && bj) ++j;
    if (c > 0 && !ai) ++j;  // a's edges used up: the rest are b's
    if (c < 0 && !bj) ++i;
  }
  return out;
}

Polygon convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x == b.x && a.y == b.y; }),
            pts.end());
  if (pts.size() < 3) return Polygon{pts};
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {  // Andrew's monotone chain
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return Polygon{h};
}

CSpace::CSpace(const Shape& lattice, Polygon footprint, double margin)
    : shape_(lattice), ix_(lattice), margin_(margin) {
  if (footprint.v.empty()) throw ParameterError("footprint: no vertices");
  if (!(std::isfinite(margin) && margin >= 0)) throw ParameterError("cspace margin must be >= 0");
  if (lattice.axes() == 3) {
    if (!lattice.axis(2).periodic) throw ParameterError("cspace: axis 2 (heading) must be periodic");
    headings_ = lattice.size(2);
  } else if (lattice.axes() != 2) {
    throw ParameterError("cspace: lattice must have 2 (x, y) or 3 (x, y, heading) axes");
  }
  footprint_ = convex_hull(footprint.v);
  for (int k = 0; k < headings_; ++k) {
    Polygon r = placed(footprint_, 0, 0, heading(k));
    for (auto& q : r.v) q = {-q.x, -q.y};  // −R(θ_k)F: base points where the footprint covers the origin
    reflected_.push_back(convex_hull(r.v));
  }
  count_.assign(lattice.cells(), 0);
  blocked_.assign(lattice.cells(), 0);
  reported_.assign(lattice.cells(), 0);
}

double CSpace::heading(int k) const { return 2.0 * std::numbers::pi * k / headings_; }

double CSpace::sweep_margin(const Shape& lattice, const Polygon& footprint) {
  const double cx = lattice.axis(0).cell_size, cy = lattice.axis(1).cell_size;
  double rmax = 0;
  for (const auto& q : footprint.v) rmax = std::max(rmax, std::hypot(q.x, q.y));
  const double dtheta = lattice.axes() == 3 ? 2.0 * std::numbers::pi / lattice.size(2) : 0.0;
  return 0.5 * std::hypot(cx, cy) + rmax * dtheta / 2.0;
}

// Configurations whose footprint (grown by margin) touches o: per heading bin, the base points
// in o ⊕ (−R(θ_k)F) — a convex polygon for a polygon, that polygon grown by r for a circle.
void CSpace::cover(const Obstacle& o, std::vector<std::int64_t>& out) const {
  const double cx = shape_.axis(0).cell_size, cy = shape_.axis(1).cell_size;
  const int nx = shape_.size(0), ny = shape_.size(1);
  const auto* p = std::get_if<Polygon>(&o);
  const Polygon hull = p ? convex_hull(p->v) : Polygon{};  // the obstacle counts by its convex hull
  for (int k = 0; k < headings_; ++k) {
    Polygon region;
    double grow = margin_ + 1e-9;  // touching counts as overlap
    if (p && hull.v.size() >= 3 && reflected_[k].v.size() >= 3) {
      region = minkowski_sum(hull, reflected_[k]);
    } else if (p) {
      std::vector<Vec2> sums;
      sums.reserve(p->v.size() * reflected_[k].v.size());
      for (const auto& a : p->v)
        for (const auto& b : reflected_[k].v) sums.push_back({a.x + b.x, a.y + b.y});
      region = convex_hull(std::move(sums));
    } else {
      const auto& c = std::get<Circle>(o);
      region = reflected_[k];
      for (auto& q : region.v) q = {q.x + c.c.x, q.y + c.c.y};
      grow += c.r;
    }
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& q : region.v) x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - grow) / cx)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::floor((x1 + grow) / cx)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - grow) / cy)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::floor((y1 + grow) / cy)));
    // The region grown by `grow` is convex, so its cells in a row are one run: find the run's
    // ends from both sides; the cells between need no test.
    const double g2 = grow * grow;
    for (int j = j0; j <= j1; ++j) {
      auto covered = [&](int i) { return distance2({i * cx, j * cy}, region) <= g2; };
      int a = i0;
      while (a <= i1 && !covered(a)) ++a;
      if (a > i1) continue;
      int b = i1;
      while (b > a && !covered(b)) --b;
      const std::int64_t row = ix_.index({0, j, k});  // axis 0 has stride 1
      for (int i = a; i <= b; ++i) out.push_back(row + i);
    }
  }
}

void CSpace::apply(const std::vector<std::int64_t>& cells, int delta) {
  for (const auto c : cells) {
    auto& n = count_[static_cast<std::size_t>(c)];
    n = static_cast<std::uint16_t>(n + delta);
    const std::uint8_t b = n > 0 ? 1 : 0;
    if (b != blocked_[static_cast<std::size_t>(c)]) {
      blocked_[static_cast<std::size_t>(c)] = b;
      flipped_.push_back(c);
    }
  }
}

int CSpace::add(const Obstacle& o) {
  covers_.emplace_back();
  live_.push_back(true);
  cover(o, covers_.back());
  apply(covers_.back(), +1);
  return static_cast<int>(covers_.size()) - 1;
}

void CSpace::move(int id, const Obstacle& o) {
  if (id < 0 || id >= static_cast<int>(covers_.size()) || !live_[id]) throw ParameterError("cspace: no obstacle " + std::to_string(id));
  std::vector<std::int64_t> next;
  cover(o, next);
  apply(next, +1);  // add first: cells covered before and after never flip
  apply(covers_[id], -1);
  covers_[id] = std::move(next);
}

void CSpace::remove(int id) {
  if (id < 0 || id >= static_cast<int>(covers_.size()) || !live_[id]) throw ParameterError("cspace: no obstacle " + std::to_string(id));
  apply(covers_[id], -1);
  covers_[id].clear();
  live_[id] = false;
}

std::vector<std::int64_t> CSpace::take_changes() {
  std::vector<std::int64_t> out;
  for (const auto c : flipped_) {
    const auto i = static_cast<std::size_t>(c);
    if (blocked_[i] != reported_[i]) {
      reported_[i] = blocked_[i];
      out.push_back(c);
    }
  }
  flipped_.clear();
  return out;
}

}  // namespace binn::lattice

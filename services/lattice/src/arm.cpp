#include "binn/lattice/arm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <variant>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {

void positive(const char* field, double v) {
  if (!(std::isfinite(v) && v > 0)) throw ParameterError(std::string("arm.") + field + ": must be > 0");
}

double cross(const Vec2& o, const Vec2& a, const Vec2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Segment ab to a convex polygon: 0 if they meet, else the least distance between an end and
// an edge or a vertex and the segment.
double segment_polygon_distance(const Vec2& a, const Vec2& b, const Polygon& p) {
  if (p.v.empty()) return std::numeric_limits<double>::infinity();
  if (contains(p, a) || contains(p, b)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.v.size(); ++i) {
    const Vec2 &u = p.v[i], &w = p.v[(i + 1) % p.v.size()];
    if (segments_cross(a, b, u, w)) return 0.0;
    d = std::min({d, segment_distance(a, u, w), segment_distance(b, u, w), segment_distance(u, a, b)});
  }
  return d;
}

}  // namespace

void ArmSpec::validate() const {
  positive("l1", l1);
  positive("l2", l2);
  if (!(std::isfinite(link_radius) && link_radius >= 0)) throw ParameterError("arm.link_radius: must be >= 0");
}

Shape arm_lattice(int n) {
  const double step = 2 * std::numbers::pi / n;
  return Shape({Axis{n, step, true}, Axis{n, step, true}});
}

double joint_angle(const Shape& joints, int axis, int index) { return 2 * std::numbers::pi * index / joints.size(axis); }

Vec2 arm_elbow(const ArmSpec& a, double th1) { return {a.base.x + a.l1 * std::cos(th1), a.base.y + a.l1 * std::sin(th1)}; }

Vec2 arm_tip(const ArmSpec& a, double th1, double th2) {
  const Vec2 e = arm_elbow(a, th1);
  return {e.x + a.l2 * std::cos(th1 + th2), e.y + a.l2 * std::sin(th1 + th2)};
}

double arm_distance(const ArmSpec& a, double th1, double th2, const Vec2& p) {
  const Vec2 e = arm_elbow(a, th1), t = arm_tip(a, th1, th2);
  return std::min(segment_distance(p, a.base, e), segment_distance(p, e, t));
}

double arm_distance(const ArmSpec& a, double th1, double th2, const Polygon& p) {
  const Vec2 e = arm_elbow(a, th1), t = arm_tip(a, th1, th2);
  return std::min(segment_polygon_distance(a.base, e, p), segment_polygon_distance(e, t, p));
}

std::vector<std::uint8_t> arm_cspace(const Shape& joints, const ArmSpec& arm, std::span<const Obstacle> obstacles,
                                     double margin) {
  arm.validate();
  if (joints.axes() != 2) throw ParameterError("arm joint lattice must have 2 axes");
  const Indexer ix(joints);
  std::vector<std::uint8_t> out(joints.cells(), 0);
  const double grow = arm.link_radius + margin + 1e-12;  // touching counts
  for (int j = 0; j < joints.size(1); ++j)
    for (int i = 0; i < joints.size(0); ++i) {
      const double t1 = joint_angle(joints, 0, i), t2 = joint_angle(joints, 1, j);
      for (const auto& o : obstacles) {
        const bool hit = std::visit(
            [&](const auto& s) {
              if constexpr (std::is_same_v<std::decay_t<decltype(s)>, Circle>) return arm_distance(arm, t1, t2, s.c) <= s.r + grow;
              else return arm_distance(arm, t1, t2, s) <= grow;
            },
            o);
        if (hit) {
          out[ix.index({i, j, 0})] = 1;
          break;
        }
      }
    }
  return out;
}

std::vector<std::uint8_t> arm_cspace(const Shape& joints, const ArmSpec& arm, std::span<const Circle> obstacles,
                                     double margin) {
  const std::vector<Obstacle> all(obstacles.begin(), obstacles.end());
  return arm_cspace(joints, arm, std::span<const Obstacle>(all), margin);
}

}  // namespace binn::lattice

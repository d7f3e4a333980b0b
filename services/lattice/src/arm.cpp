#include "binn/lattice/arm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {

void positive(const char* field, double v) {
  if (!(std::isfinite(v) && v > 0)) throw ParameterError(std::string("arm.") + field + ": must be > 0");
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

std::vector<std::uint8_t> arm_cspace(const Shape& joints, const ArmSpec& arm, std::span<const Circle> obstacles,
                                     double margin) {
  arm.validate();
  if (joints.axes() != 2) throw ParameterError("arm joint lattice must have 2 axes");
  const Indexer ix(joints);
  std::vector<std::uint8_t> out(joints.cells(), 0);
  for (int j = 0; j < joints.size(1); ++j)
    for (int i = 0; i < joints.size(0); ++i) {
      const double t1 = joint_angle(joints, 0, i), t2 = joint_angle(joints, 1, j);
      for (const auto& o : obstacles)
        if (arm_distance(arm, t1, t2, o.c) <= o.r + arm.link_radius + margin + 1e-12) {
          out[ix.index({i, j, 0})] = 1;
          break;
        }
    }
  return out;
}

}  // namespace binn::lattice

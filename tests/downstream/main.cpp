// Plans across a wall with binn::lattice and moves a two-link arm with binn::control, from an
// installed binn package. Prints "reached LENGTH STEPS" and the arm's tip after one step.
#include <cstdio>
#include <vector>

#include "binn/control/two_link.hpp"
#include "binn/lattice/isa.hpp"
#include "binn/lattice/planner.hpp"

int main() {
  using namespace binn::lattice;
  const Shape shape = Shape::grid2d(20, 10);
  std::vector<std::uint8_t> blocked(shape.cells(), 0);
  for (int y = 0; y < 8; ++y) blocked[static_cast<std::size_t>(y * 20 + 10)] = 1;  // a wall with a gap at the bottom
  const PlanResult r = plan(shape, blocked, {2, 2, 0}, {17, 2, 0}, PlanOptions{});
  binn::control::TwoLinkArm arm(binn::control::TwoLinkParams{});
  arm.step(Eigen::Vector2d(1.0, 0.0), 0.01);
  const Eigen::Vector2d tip = arm.tip();
  std::printf("%s %.6f %d kernels %s tip %.3f %.3f\n", r.reached ? "reached" : "not-reached", r.length, r.steps,
              to_string(isa_in_use()), tip.x(), tip.y());
  return r.reached ? 0 : 1;
}

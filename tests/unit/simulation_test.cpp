// The world's Box2D simulation: which commands are one lattice step (binn-world refuses the
// others and holds the body; a command to (0, 0) once drove 26 robots through walls).
#include <gtest/gtest.h>

#include "binn/world/scenario.hpp"
#include "binn/world/simulation.hpp"
#include "scenario_files.hpp"

namespace binn::world {
namespace {

using test_files::write;

TEST(Simulation, OnlyANeighbouringCellOfTheBodysSegmentIsOneStep) {
  const Scenario s = load_scenario(write("sim1.yaml",
                                         "name: s\nworld: {width: 6, height: 4, resolution: 0.5}\n"
                                         "targets:\n  - {id: g, at: [5, 1]}\n"
                                         "robots:\n  - {id: r1, radius: 0.2, start: [1, 1], target: g, speed: 1.0}\n"));
  Simulation sim(s);
  EXPECT_TRUE(sim.one_step(0, {1.0, 1.0}));   // stay
  EXPECT_TRUE(sim.one_step(0, {1.5, 1.5}));   // diagonal
  EXPECT_TRUE(sim.one_step(0, {0.5, 1.0}));
  EXPECT_FALSE(sim.one_step(0, {2.5, 1.0}));  // three cells
  EXPECT_FALSE(sim.one_step(0, {0.0, 0.0}));  // two nodes from the body
  EXPECT_FALSE(sim.one_step(0, {3.0, 3.0}));
  EXPECT_FALSE(sim.one_step(0, {1.25, 1.0})); // not a cell centre
  // Half-way to (1.5, 1): it may leave by either end of its segment, to a neighbour of that end.
  sim.command(0, {1.5, 1.0});
  for (int i = 0; i < 25; ++i) sim.step(0.01);
  EXPECT_GT(sim.position(0).x, 1.1);
  EXPECT_LT(sim.position(0).x, 1.4);
  EXPECT_TRUE(sim.one_step(0, {2.0, 1.0}));   // on from (1.5, 1)
  EXPECT_TRUE(sim.one_step(0, {0.5, 1.5}));   // back by (1, 1)
  EXPECT_FALSE(sim.one_step(0, {3.0, 1.0}));   // three nodes from the body's nearest
  EXPECT_FALSE(sim.one_step(0, {1.0, 3.0}));
  EXPECT_FALSE(sim.one_step(0, {5.0, 1.0}));  // from afar (the (0, 0) of session 9 on a 32 m map)
}

// A body held on its way to a via node (its robot killed there): a restarted robot plans from
// the node nearest the body, which is that via, an end of neither the old segment nor the new
// command (session 10: such a restart's first command was refused). It steps from there, and the
// body goes on via that node.
TEST(Simulation, AHeldBodyStepsFromTheNodeNearestIt) {
  const Scenario s = load_scenario(write("sim3.yaml",
                                         "name: s\nworld: {width: 6, height: 4, resolution: 0.5}\n"
                                         "targets:\n  - {id: g, at: [5, 1]}\n"
                                         "robots:\n  - {id: r1, radius: 0.2, start: [1, 1], target: g, speed: 1.0}\n"));
  Simulation sim(s);
  sim.command(0, {1.5, 1.0});
  for (int i = 0; i < 35; ++i) sim.step(0.01);  // x ~ 1.35: nearer (1.5, 1)
  ASSERT_TRUE(sim.one_step(0, {1.0, 1.5}));     // back by (1, 1): via (1.5, 1), its nearer end
  sim.command(0, {1.0, 1.5});
  sim.step(0.01);
  ASSERT_GT(sim.position(0).x, 1.3);
  ASSERT_LT(sim.position(0).x, 1.49);
  sim.hold(0);
  for (int i = 0; i < 20; ++i) sim.step(0.01);
  EXPECT_LT(sim.position(0).x, 1.49) << "held where it stood";
  EXPECT_TRUE(sim.one_step(0, {2.0, 1.0}));   // on from (1.5, 1), the node nearest the body
  EXPECT_TRUE(sim.one_step(0, {2.0, 1.5}));
  EXPECT_FALSE(sim.one_step(0, {0.5, 1.5}));  // from (1, 1): two nodes from the nearest
  EXPECT_FALSE(sim.one_step(0, {1.0, 2.0}));
  sim.command(0, {2.0, 1.0});
  for (int i = 0; i < 100; ++i) {
    sim.step(0.01);
    EXPECT_NEAR(sim.position(0).y, 1.0, 1e-3) << "straight on via (1.5, 1)";
  }
  EXPECT_NEAR(sim.position(0).x, 2.0, 1e-3);
}

// A start between lattice nodes (room_eight_robots: (12.24, 12.24) on 0.5 m cells): its robot
// plans from the nearest node, (12, 12); a neighbour of that node is one step.
TEST(Simulation, AStartBetweenNodesStepsFromTheNearestNode) {
  const Scenario s = load_scenario(write("sim2.yaml",
                                         "name: s\nworld: {width: 16, height: 16, resolution: 0.5}\n"
                                         "targets:\n  - {id: g, at: [3, 3]}\n"
                                         "robots:\n  - {id: r1, radius: 0.3, start: [12.24, 12.24], target: g, speed: 1.0}\n"));
  Simulation sim(s);
  EXPECT_TRUE(sim.one_step(0, {11.5, 11.5}));
  EXPECT_TRUE(sim.one_step(0, {12.0, 12.0}));
  EXPECT_FALSE(sim.one_step(0, {10.5, 11.5}));
  EXPECT_FALSE(sim.one_step(0, {12.24, 11.74}));  // not a node
}

}  // namespace
}  // namespace binn::world

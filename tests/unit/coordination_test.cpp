// The multi-robot rule (binn/lattice/coordination.hpp) on synthetic conflicts: a small grid
// world, every robot at rest at a cell centre each step (equal speeds), candidates ordered by
// each robot's own shortest-path distance (the rule does not care what orders them), PIBT's
// priority (steps off the goal, plus a tie-break). Each step is checked independently of the
// rule: no two robots in one cell, no swap, no crossing diagonals, discs apart along the moves.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "binn/lattice/coordination.hpp"

namespace {

using binn::lattice::Vec2;
namespace coord = binn::lattice::coord;

struct Cell {
  int x{0}, y{0};
  bool operator==(const Cell&) const = default;
};

class Grid {
 public:
  explicit Grid(std::vector<std::string> rows) : rows_(std::move(rows)) {}
  int w() const { return static_cast<int>(rows_[0].size()); }
  int h() const { return static_cast<int>(rows_.size()); }
  bool free(int x, int y) const { return x >= 0 && y >= 0 && x < w() && y < h() && rows_[y][x] != '@'; }
  // 8-connected moves without corner cutting (both orthogonal cells free for a diagonal).
  std::vector<Cell> moves(const Cell& c) const {
    std::vector<Cell> out;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !free(c.x + dx, c.y + dy)) continue;
        if (dx != 0 && dy != 0 && (!free(c.x + dx, c.y) || !free(c.x, c.y + dy))) continue;
        out.push_back({c.x + dx, c.y + dy});
      }
    return out;
  }
  // Octile distances to goal (Dijkstra by repeated relaxation: the grids are tiny).
  std::vector<double> distances(const Cell& goal) const {
    std::vector<double> d(static_cast<std::size_t>(w() * h()), std::numeric_limits<double>::infinity());
    d[idx(goal)] = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (int y = 0; y < h(); ++y)
        for (int x = 0; x < w(); ++x) {
          if (!free(x, y)) continue;
          for (const auto& n : moves({x, y})) {
            const double v = d[idx(n)] + std::hypot(n.x - x, n.y - y);
            if (v < d[idx({x, y})] - 1e-12) d[idx({x, y})] = v, changed = true;
          }
        }
    }
    return d;
  }
  std::size_t idx(const Cell& c) const { return static_cast<std::size_t>(c.y * w() + c.x); }

 private:
  std::vector<std::string> rows_;
};

struct Robot {
  Cell at, goal;
  int off_goal{0};
};

struct Run {
  bool all_on_goal{false};
  int steps{0};
  std::vector<std::vector<Cell>> paths;
  std::vector<int> waits;  // steps each robot stood still while off its goal
};

Vec2 centre(const Cell& c) { return {static_cast<double>(c.x), static_cast<double>(c.y)}; }

// The grid's dead ends, marked where they hold one of `goals`.
coord::DeadEnds dead_ends(const Grid& g, const std::vector<Cell>& goals) {
  std::vector<std::size_t> gi;
  for (const auto& c : goals) gi.push_back(g.idx(c));
  return coord::dead_ends(static_cast<std::size_t>(g.w() * g.h()), [&](std::size_t v, std::vector<std::size_t>& out) {
    const Cell c{static_cast<int>(v) % g.w(), static_cast<int>(v) / g.w()};
    if (!g.free(c.x, c.y)) return;
    for (const auto& n : g.moves(c)) out.push_back(g.idx(n));
  }, gi);
}

// Runs until every robot stands on its goal (or max_steps), checking every step. Each robot
// flags its moves into dead ends holding another robot's goal (`pockets`) and announces its
// goal (`goals`), as the robots do.
Run simulate(const Grid& g, std::vector<Robot> robots, int max_steps, double radius = 0.3, bool pockets = true,
             bool goals = true) {
  Run run;
  run.paths.resize(robots.size());
  run.waits.assign(robots.size(), 0);
  std::vector<std::vector<double>> dist;
  std::vector<coord::DeadEnds> dead;  // per robot: marked with the others' goals
  for (std::size_t i = 0; i < robots.size(); ++i) {
    dist.push_back(g.distances(robots[i].goal));
    std::vector<Cell> others;
    for (std::size_t j = 0; j < robots.size(); ++j)
      if (j != i) others.push_back(robots[j].goal);
    dead.push_back(dead_ends(g, others));
  }
  for (std::size_t i = 0; i < robots.size(); ++i) run.paths[i].push_back(robots[i].at);
  for (int step = 0; step < max_steps; ++step) {
    bool done = true;
    for (const auto& r : robots) done = done && r.at == r.goal;
    if (done) {
      run.all_on_goal = true;
      run.steps = step;
      return run;
    }
    std::vector<coord::Agent> agents;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      auto& r = robots[i];
      coord::Agent a;
      a.at = centre(r.at);
      a.radius = radius;
      a.speed = 1.0;
      a.grid_speed = true;  // every step the same duration, as on a MAPF grid
      if (goals) a.goal = centre(r.goal);
      std::vector<Cell> cands = g.moves(r.at);
      cands.push_back(r.at);
      std::stable_sort(cands.begin(), cands.end(), [&](const Cell& p, const Cell& q) { return dist[i][g.idx(p)] < dist[i][g.idx(q)]; });
      for (const auto& c : cands) {
        a.candidates.push_back(centre(c));
        a.pocket.push_back(pockets && dead[i].into_goal_pocket(g.idx(r.at), g.idx(c)));
      }
      r.off_goal = r.at == r.goal ? 0 : r.off_goal + 1;
      a.priority = r.off_goal + static_cast<double>(robots.size() - i) / static_cast<double>(robots.size() + 1);
      agents.push_back(a);
    }
    const auto d = coord::decide(agents, 0.05);
    EXPECT_EQ(d.vetoed, 0u) << "step " << step << ": the recursion left a conflict for the safety pass";
    std::vector<Cell> next;
    for (const auto& p : d.next) next.push_back({static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))});
    // Independent checks of the joint move.
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const Cell a0 = robots[i].at, a1 = next[i];
      EXPECT_LE(std::max(std::abs(a1.x - a0.x), std::abs(a1.y - a0.y)), 1) << "robot " << i << " jumped";
      EXPECT_TRUE(g.free(a1.x, a1.y));
      for (std::size_t j = i + 1; j < robots.size(); ++j) {
        const Cell b0 = robots[j].at, b1 = next[j];
        EXPECT_FALSE(a1 == b1) << "step " << step << ": robots " << i << " and " << j << " in one cell";
        EXPECT_FALSE(a1 == b0 && b1 == a0) << "step " << step << ": robots " << i << " and " << j << " swap";
        // Discs sampled along both moves (same duration: grid speed), and crossing diagonals.
        for (int s = 0; s <= 20; ++s) {
          const double t = s / 20.0;
          const double ax = a0.x + t * (a1.x - a0.x), ay = a0.y + t * (a1.y - a0.y);
          const double bx = b0.x + t * (b1.x - b0.x), by = b0.y + t * (b1.y - b0.y);
          EXPECT_GE(std::hypot(ax - bx, ay - by), 2 * radius) << "step " << step << ": robots " << i << " and " << j << " touch";
        }
      }
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (next[i] == robots[i].at && !(robots[i].at == robots[i].goal)) ++run.waits[i];
      robots[i].at = next[i];
      run.paths[i].push_back(next[i]);
    }
  }
  run.steps = max_steps;
  return run;
}

bool visits(const std::vector<Cell>& path, const Cell& c) {
  return std::find(path.begin(), path.end(), c) != path.end();
}

TEST(Coordination, LeastDistanceOfTwoMotions) {
  // Head-on along x at 1 m/s from 2 m apart: they meet in the middle.
  EXPECT_NEAR(coord::least_distance({{0, 0}, {1, 0}, 1}, {{2, 0}, {1, 0}, 1}), 0.0, 1e-12);
  // Following: the leader moves on as the follower arrives where it was.
  EXPECT_NEAR(coord::least_distance({{0, 0}, {1, 0}, 1}, {{1, 0}, {2, 0}, 1}), 1.0, 1e-12);
  // Following with a 90° turn of the leader: closest at half-way, 1/√2.
  EXPECT_NEAR(coord::least_distance({{0, 0}, {1, 0}, 1}, {{1, 0}, {1, 1}, 1}), std::sqrt(0.5), 1e-12);
  // Crossing diagonals (grid speed: both take the same time) meet in the centre.
  EXPECT_NEAR(coord::least_distance({{0, 0}, {1, 1}, std::sqrt(2.0)}, {{1, 0}, {0, 1}, std::sqrt(2.0)}), 0.0, 1e-12);
  // A robot standing next to another's goal: the end positions count (they hold there).
  EXPECT_NEAR(coord::least_distance({{0, 0}, {0, 0}, 1}, {{3, 0}, {1, 0}, 1}), 1.0, 1e-12);
  // A slower leader is caught up with: 0.5 m/s for 1 m vs 1 m/s for 1.5 m; at 1.5 s the
  // follower has arrived and the leader is 0.25 m ahead.
  EXPECT_NEAR(coord::least_distance({{1, 0}, {2, 0}, 0.5}, {{0, 0}, {1.5, 0}, 1}), 0.25, 1e-12);
}

TEST(Coordination, HeadOnSwapInAOneCellCorridor) {
  // Two robots swap ends of a 1-cell corridor between two rooms, starting face to face inside
  // it. The higher-priority one pushes the other back out into its room, where it steps aside
  // (priority inheritance), then both go on.
  const Grid g({"...@@@@@@...",
                "............",
                "...@@@@@@..."});
  const auto run = simulate(g, {{{3, 1}, {11, 1}}, {{8, 1}, {0, 1}}}, 60);
  ASSERT_TRUE(run.all_on_goal);
  int east = 0;
  for (const auto& c : run.paths[1]) east = std::max(east, c.x);
  EXPECT_GE(east, 9) << "r1 was pushed back out of the corridor into the east room";
  EXPECT_LE(run.steps, 30);
}

TEST(Coordination, ThreeCycleInATwoByTwoBlock) {
  // Three robots in a closed 2x2 block (one free cell) each take the next one's cell.
  const Grid g({"@@@@",
                "@..@",
                "@..@",
                "@@@@"});
  const auto run = simulate(g, {{{1, 1}, {2, 1}}, {{2, 1}, {2, 2}}, {{2, 2}, {1, 2}}}, 30);
  ASSERT_TRUE(run.all_on_goal);
  EXPECT_LE(run.steps, 12);
}

TEST(Coordination, AGoalInsideADoor) {
  // r0's goal is the door of a wall; r1 must go through it from the west room to the east one.
  // r0 arrives first, parks in the door, is pushed through by r1's rising priority and returns.
  const Grid g({".....@.....",
                ".....@.....",
                "...........",
                ".....@.....",
                ".....@....."});
  const auto run = simulate(g, {{{4, 2}, {5, 2}}, {{0, 2}, {10, 2}}}, 80);
  ASSERT_TRUE(run.all_on_goal);
  EXPECT_TRUE(visits(run.paths[1], {5, 2})) << "r1 went through the door";
  // r0 left its goal at some point to let r1 by.
  int on = 0;
  for (std::size_t s = 1; s + 1 < run.paths[0].size(); ++s) on += run.paths[0][s] == Cell{5, 2};
  EXPECT_LT(on, static_cast<int>(run.paths[0].size()) - 2) << "r0 stepped out of the door";
}

TEST(Coordination, ARobotFollowsAnotherWithoutWaiting) {
  // Same direction along a corridor, one cell apart: the follower moves into the cell the
  // leader leaves in the same step (no gap opens), and neither waits.
  const Grid g({"@@@@@@@@@@",
                "..........",
                "@@@@@@@@@@"});
  const auto run = simulate(g, {{{1, 1}, {9, 1}}, {{0, 1}, {8, 1}}}, 30);
  ASSERT_TRUE(run.all_on_goal);
  EXPECT_EQ(run.steps, 8);
  EXPECT_EQ(run.waits[0], 0);
  EXPECT_EQ(run.waits[1], 0);
}

TEST(Coordination, AParkedRobotStepsAsideAndComesBack) {
  // r0 starts on its goal in the corridor, r1 must pass through that cell; a niche beside it.
  const Grid g({"@@@@.@@@@",
                ".........",
                "@@@@@@@@@"});
  const auto run = simulate(g, {{{4, 1}, {4, 1}}, {{0, 1}, {8, 1}}}, 40);
  ASSERT_TRUE(run.all_on_goal);
  EXPECT_TRUE(visits(run.paths[0], {4, 0}) || visits(run.paths[0], {3, 1}) || visits(run.paths[0], {5, 1}))
      << "r0 stepped aside";
  EXPECT_TRUE(visits(run.paths[1], {4, 1})) << "r1 passed through r0's goal";
}

TEST(Coordination, DeadEndsArePeeledFromTheMap) {
  // A room (x 1..3) with a pocket below it at (2, 4) and a 1-cell corridor (x 4..6, y 2) that
  // ends in a wall; diagonals are not cut past the walls.
  const Grid g({"@@@@@@@@",
                "@...@@@@",
                "@......@",
                "@...@@@@",
                "@@.@@@@@",
                "@@@@@@@@"});
  const auto d = dead_ends(g, {{5, 2}});
  for (const Cell c : {Cell{2, 4}, Cell{4, 2}, Cell{5, 2}, Cell{6, 2}}) EXPECT_TRUE(d.dead[g.idx(c)]) << c.x << "," << c.y;
  for (const Cell c : {Cell{1, 1}, Cell{2, 2}, Cell{3, 2}, Cell{2, 3}}) EXPECT_FALSE(d.dead[g.idx(c)]) << c.x << "," << c.y;
  EXPECT_EQ(d.parent[g.idx({6, 2})], static_cast<std::int64_t>(g.idx({5, 2})));
  EXPECT_EQ(d.parent[g.idx({4, 2})], static_cast<std::int64_t>(g.idx({3, 2})));
  EXPECT_EQ(d.parent[g.idx({2, 4})], static_cast<std::int64_t>(g.idx({2, 3})));
  // The corridor holds the goal at (5, 2) from its mouth on; the end beyond it and the pocket do not.
  EXPECT_TRUE(d.into_goal_pocket(g.idx({3, 2}), g.idx({4, 2})));
  EXPECT_TRUE(d.into_goal_pocket(g.idx({4, 2}), g.idx({5, 2})));
  EXPECT_FALSE(d.into_goal_pocket(g.idx({5, 2}), g.idx({6, 2})));
  EXPECT_FALSE(d.into_goal_pocket(g.idx({5, 2}), g.idx({4, 2}))) << "out of the dead end is not into it";
  EXPECT_FALSE(d.into_goal_pocket(g.idx({2, 3}), g.idx({2, 4})));
}

TEST(Coordination, APushedRobotKeepsOutOfAnothersGoalPocket) {
  // MovingAI random-32-32-20, k = 64 (session 10): r0 parked on its goal in a corridor beside
  // a 1-cell pocket that is r1's goal. Pushed by r1, r0 stepped aside into the pocket, and the
  // two stood each on the other's goal for ever. Now it steps along the corridor instead.
  const Grid g({"@@@@@@@@@",
                ".........",
                "@@@@.@@@@"});
  const auto run = simulate(g, {{{4, 1}, {4, 1}}, {{0, 1}, {4, 2}}}, 40);
  ASSERT_TRUE(run.all_on_goal);
  EXPECT_FALSE(visits(run.paths[0], {4, 2})) << "r0 entered r1's pocket";
  EXPECT_LE(run.steps, 12);
}

TEST(Coordination, APairSwapsOutOfADeadEndCorridor) {
  // r0 (higher priority) at (5, 2) wants the end of a dead-end corridor, (6, 2), where r1
  // stands; r1 wants out to the room. r1 cannot be pushed (its only move is r0's cell), so r0
  // retreats and pulls r1 after it until the room lets them pass (PIBT's swap).
  const Grid g({"@@@@@@@@",
                "@...@@@@",
                "@......@",
                "@...@@@@",
                "@@@@@@@@"});
  const auto run = simulate(g, {{{5, 2}, {6, 2}}, {{6, 2}, {1, 2}}}, 40);
  ASSERT_TRUE(run.all_on_goal);
  EXPECT_TRUE(visits(run.paths[0], {3, 2})) << "r0 backed out of the corridor into the room";
  EXPECT_LE(run.steps, 20);
  // Without the pocket flags the pull stops inside the corridor and the pair pushes and pulls
  // each other for ever.
  EXPECT_FALSE(simulate(g, {{{5, 2}, {6, 2}}, {{6, 2}, {1, 2}}}, 40, 0.3, false).all_on_goal);
}

TEST(Coordination, APushedRobotKeepsOffItsPushersGoal) {
  // MovingAI random-32-32-20, k = 64, rows 65-128 (session 11), map cells (0..5, 18..23): r1
  // parked on its goal (2, 3) below a 1-cell corridor cell (2, 2), r0's goal, and r2 parked on
  // its goal east of r1. r0 came from the west and pushed r1 up onto r0's goal; r0 pushed it
  // on to reach its goal, r1 pushed r0 back down to reach its own, and so on: the two traded
  // goals every 4 s until the time limit. Pushed, r1 now steps east (pushing r2 aside) and
  // both come back.
  const Grid g({"@.....",
                "......",
                ".@.@..",
                "......",
                "..@.@.",
                "......"});
  const std::vector<Robot> robots{{{1, 3}, {2, 2}}, {{2, 3}, {2, 3}}, {{3, 3}, {3, 3}}};
  const auto run = simulate(g, robots, 60);
  ASSERT_TRUE(run.all_on_goal);
  EXPECT_FALSE(visits(run.paths[1], {2, 2})) << "r1 was pushed onto r0's goal";
  EXPECT_LE(run.steps, 8);
  // Without the goals: the livelock.
  EXPECT_FALSE(simulate(g, robots, 60, 0.3, true, false).all_on_goal);
}

TEST(Coordination, InTransitRobotsAreKeptClearOf) {
  // Robot 1 is half-way to (1, 0); robot 0, at rest next to that cell, may not take it.
  coord::Agent moving;
  moving.at = {0.5, 0};
  moving.at_rest = false;
  moving.to = {1, 0};
  moving.radius = 0.3;
  coord::Agent resting;
  resting.at = {2, 0};
  resting.radius = 0.3;
  resting.candidates = {{1, 0}, {2, 0}};
  resting.priority = 100;  // even with the higher priority
  const auto d = coord::decide({resting, moving}, 0.05);
  EXPECT_DOUBLE_EQ(d.next[0].x, 2.0);
  EXPECT_DOUBLE_EQ(d.next[1].x, 1.0);
}

}  // namespace

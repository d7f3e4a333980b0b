#pragma once
/// Multi-robot coordination: one decision step of binn's decentralised rule (docs/multi-robot.md).
///
/// PIBT (Okumura et al., "Priority inheritance with backtracking for iterative multi-agent path
/// finding", AIJ 2022) with two changes: each robot's candidate cells are ordered by its own
/// activity landscape (not a distance table), and conflicts are geometric — two robots conflict
/// when their discs, moving along their straight cell-to-cell segments at their speeds from now
/// on (and holding at the end), come closer than their radii plus a margin. That covers the
/// vertex, swap, crossing-diagonal and corner conflicts of a grid and works for robots larger
/// than a cell or on different lattices. Robots in transit between cell centres are not
/// re-planned: their motions are fixed and everyone else keeps clear of them.
///
/// Every robot runs this same function on the same inputs (the intents of tick k: every
/// robot's position, candidates and priority) and executes its own result, so the joint
/// decision is the same in every process without a leader. Pure C++: no DDS.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "binn/lattice/cspace.hpp"

namespace binn::lattice::coord {

struct Agent {
  Vec2 at;             ///< where it is now (m)
  double radius{0.25}; ///< m
  double speed{1.0};   ///< m/s
  bool grid_speed{false};  ///< a diagonal step takes as long as a straight one (the world's grid_speed)
  bool at_rest{true};  ///< at a cell centre, free to decide; false: in transit to `to`
  Vec2 to;             ///< in transit: the cell centre it is moving to
  /// At rest: the positions it would go to, best first (its own landscape's order); staying
  /// (== at) is one of them. Empty: it stays.
  std::vector<Vec2> candidates;
  /// Per candidate (empty: none is): the move goes deeper into a goal pocket — a dead end of
  /// the map (see dead_ends()) that holds another robot's goal. Pushed, the robot takes those
  /// last; and a robot that can leave only into such pockets or the pusher's cell is pulled
  /// out instead of pushed (PIBT's swap, decide()).
  std::vector<bool> pocket;
  /// Its goal cell, if it has one. Pushed, a robot takes the moves onto another robot's goal
  /// after its other moves that do not improve on staying, and the moves onto the goal of a
  /// robot pushing it last of all: pushed off its goal onto its pusher's, it is pushed on as
  /// soon as the pusher arrives, and the pair can trade the two goals for ever (PIBT's
  /// livelock, docs/multi-robot.md).
  std::optional<Vec2> goal;
  double priority{0.0};  ///< higher decides first; ties: lower index first
};

/// A straight motion from `from` to `to` at `speed`, starting now, holding at `to` after.
struct Motion {
  Vec2 from, to;
  double speed{1.0};
};

/// The motion of agent a to position p under the world's speed rule (grid_speed: the
/// Euclidean speed scaled by d / max(|dx|, |dy|)).
Motion motion_of(const Agent& a, const Vec2& p);
/// Least distance between two discs' centres moving along m1 and m2 from now on.
double least_distance(const Motion& m1, const Motion& m2);

struct Decision {
  std::vector<Vec2> next;        ///< per agent: where it goes (in transit: its `to`)
  std::vector<bool> pushed;      ///< per agent: decided inside another's recursion (priority inheritance)
  std::size_t vetoed{0};         ///< moves the final safety pass turned into stays (0 unless the rule has a bug)
};

/// One decision step over all agents. `margin` (m) is added to every pair's radii.
///
/// PIBT's swap (Okumura, IJCAI 2023): when agent i's best candidate is the cell of an agent j
/// at rest whose best candidate is i's cell, and every other move of j goes into a goal pocket
/// (or j has none), pushing j cannot free i's way — j would come straight back. i then tries
/// its candidates in reverse order instead, and when it moves away, j follows it into the cell
/// it left (j is pulled, out of the dead end, until a cell where the two can pass).
Decision decide(const std::vector<Agent>& agents, double margin = 0.05);

/// The dead ends of a graph with nodes 0..n−1 and a symmetric adjacency (`neighbours(v, out)`
/// appends v's neighbours): the nodes that repeatedly removing nodes of degree ≤ 1 removes —
/// the trees hanging off the graph's 2-core (pockets, dead-end corridors), and components that
/// are trees. A robot that enters one can only come back the way it went in.
struct DeadEnds {
  std::vector<bool> dead;             ///< per node: removed (a dead end)
  std::vector<std::int64_t> parent;   ///< per dead node: the neighbour it hung from (toward the 2-core); −1 for none
  std::vector<bool> holds_goal;       ///< per dead node: it or a node deeper in its dead end is a goal
  /// Whether the move from → to goes one node deeper into a dead end that holds a goal.
  bool into_goal_pocket(std::size_t from, std::size_t to) const {
    return to < dead.size() && dead[to] && holds_goal[to] && parent[to] == static_cast<std::int64_t>(from);
  }
};
DeadEnds dead_ends(std::size_t n, const std::function<void(std::size_t, std::vector<std::size_t>&)>& neighbours,
                   const std::vector<std::size_t>& goals);

}  // namespace binn::lattice::coord

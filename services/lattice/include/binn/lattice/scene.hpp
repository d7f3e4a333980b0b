#pragma once
/// Dynamic planning: the loop a robot runs (integrate the lattice continuously, move one cell
/// per 1/v time units), and a scripted-scene driver that moves targets and obstacles along
/// routes for it. binn-robot (mobile robots and arms) runs DynamicPlanner::cycle with inputs
/// from DDS; the claim tests' run_scene() runs the same cycle on a Scene, and so does the bench.
/// No DDS, no physics.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "binn/lattice/model.hpp"
#include "binn/lattice/network.hpp"
#include "binn/lattice/neighbourhood.hpp"
#include "binn/lattice/shape.hpp"

namespace binn::lattice {

/// The planning loop of one robot over a lattice whose inputs change while it runs.
class DynamicPlanner {
 public:
  /// @throws ParameterError for invalid parameters (including a super-critical gain).
  DynamicPlanner(const Shape& shape, const ModelParams& model, const NeighbourhoodSpec& nb = {}, int threads = 1);
  DynamicPlanner(const Shape& shape, const ModelParams& model, Neighbourhood nb, int threads = 1);

  /// Replaces the obstacle set (dense occupancy, Indexer order; non-zero = blocked). Only the
  /// cells that changed touch the network.
  void set_blocked(std::span<const std::uint8_t> blocked);
  /// Applies the cells that changed in `blocked` (dense indices, e.g. CSpace::take_changes()).
  void apply_changes(std::span<const std::int64_t> changed, std::span<const std::uint8_t> blocked);
  /// Replaces the target set.
  void set_targets(std::span<const Cell> targets);
  /// Integrates the network for `duration` time units in steps of at most max_step.
  void integrate(double duration, double max_step);
  /// The next cell for a robot at `at`: eq. (2.8) (or the model's variant).
  Move next_move(const Cell& at) const { return net_.next_move(at); }

  /// What one cycle decided: the move, and whether it breaks the robot's motion rule.
  struct Decision {
    Move move;                ///< stay() when there was no cell to plan from
    bool broke_rule{false};   ///< not one of the rule's moves: the robot must not make it
  };
  /// One cycle of the planning loop every robot runs — binn-robot's mobile and arm robots, the
  /// scene driver run_scene() and the bench (issue 19). After the scene of now is in
  /// (set_blocked or apply_changes, set_targets): the lattice integrated for `dt` in steps of
  /// at most max_step, then the next move from `from` (eq. 2.8), checked against the robot's
  /// motion rule `rule` (a car's primitives, held apart from the planner's own lattice, so that
  /// a planner on the wrong lattice is caught; nullptr: not checked). No `from` (no pose yet):
  /// integrated only.
  Decision cycle(double dt, double max_step, const std::optional<Cell>& from, const Neighbourhood* rule = nullptr);

  const Network<double>& network() const { return net_; }
  Network<double>& network() { return net_; }
  const std::vector<std::uint8_t>& blocked() const { return blocked_; }

 private:
  Network<double> net_;
  std::vector<std::uint8_t> blocked_;
  std::vector<Cell> targets_;
};

/// A piecewise-linear route through waypoints (lattice coordinates, cells) at a speed in
/// cells per time unit, starting after a delay.
struct Route {
  enum class Mode { Once, Loop, BackAndForth };
  std::vector<std::array<double, 3>> points;  ///< at least one; one point = standing still
  double speed{0.0};                          ///< cells per time unit, >= 0
  double delay{0.0};                          ///< time spent at the first point before moving
  Mode mode{Mode::Once};                      ///< Once: stop at the end

  /// Position at time t (continuous).
  std::array<double, 3> at(double t) const;
  /// The cell at time t: the position rounded to the nearest cell.
  Cell cell_at(double t) const;
  /// Time at which a Once route arrives at its last point.
  double end_time() const;
};

/// A rigid set of cells moved along a route: cells are offsets from the route's position.
struct MovingObstacle {
  std::vector<Cell> cells;
  Route route;
};

struct SceneTarget {
  std::string id;
  Route route;
  double vanish_at{std::numeric_limits<double>::infinity()};  ///< leaves the scene at this time
  bool vanish_when_caught{true};
};

/// A sudden change: obstacles added or removed at a time, or when the robot first enters a
/// box of cells (inclusive corners, every axis).
struct SceneEvent {
  double at{std::numeric_limits<double>::infinity()};
  bool on_enter{false};
  Cell region_lo{}, region_hi{};
  std::vector<Cell> add_obstacles, remove_obstacles;
};

struct SceneRobot {
  Cell start{};
  double speed{10.0};  ///< cells (moves) per time unit
};

struct Scene {
  Shape shape{Shape::grid2d(30, 30)};
  std::vector<Cell> static_obstacles;
  std::vector<MovingObstacle> moving_obstacles;
  std::vector<SceneEvent> events;
  std::vector<SceneTarget> targets;
  SceneRobot robot;
  ModelParams model{};
  NeighbourhoodSpec neighbourhood{};
  std::optional<CarSpec> car;  ///< set: the robot is a nonholonomic car (its primitives replace the neighbourhood)
  double dt{1e-3};       ///< integration step (time units)
  double duration{10.0}; ///< the run ends here at the latest
  /// All: every target must be caught; Closest: the run's goal is any one target (the
  /// thesis' "catch the closest target") and it ends at the first catch.
  enum class Goal { All, Closest };
  Goal goal{Goal::All};
  bool stop_when_done{true};  ///< end the run as soon as the goal is met
  /// A target is caught when it is within this distance (cells, Euclidean) of the robot. 1 =
  /// the same or an edge-adjacent cell, so a robot and a target that meet head-on cannot jump
  /// past each other between two moves; 0 = the same cell only.
  double catch_distance{1.0};

  /// @throws ParameterError naming what is wrong (robot outside the lattice, bad speed...).
  void validate() const;
};

struct TimedCell {
  double t{0.0};
  Cell cell{};
  double clearance{0.0};  ///< robot points: distance to the nearest obstacle cell at that time
};

struct SceneResult {
  std::vector<TimedCell> robot;                 ///< start, then every executed move
  std::vector<std::vector<TimedCell>> targets;  ///< per target: every cell change while present
  int steps{0};                                 ///< moves executed
  double length{0.0};                           ///< Σ metric length of the moves
  std::vector<int> caught;                      ///< per target: -1, or the index into robot of the catch
  std::vector<double> catch_time;               ///< per target: time of the catch (inf if not caught)
  int collisions{0};                            ///< times the robot's cell became an obstacle
  double end_time{0.0};
  double min_clearance{std::numeric_limits<double>::infinity()};  ///< min distance robot → obstacle cell
  std::vector<double> event_time;               ///< per event: when it fired (inf if never)
  int broken_moves{0};                          ///< moves that broke the car's motion rule (not made)
  bool all_caught() const;
  bool any_caught() const;
  /// Mean clearance over the robot's points (the start and every move).
  double mean_clearance() const;
};

/// Runs a scene: at each dt the targets and obstacles take their scripted positions, the
/// network integrates, and every 1/v the robot takes the next move. A target is caught when
/// it is within Scene::catch_distance of the robot.
/// @throws ParameterError from Scene::validate().
SceneResult run_scene(const Scene& scene);

/// The cells of a dense occupancy array that are blocked (non-zero), in Indexer order.
std::vector<Cell> blocked_cells(const Shape& shape, std::span<const std::uint8_t> blocked);

/// Distance (lattice metric) from c to the nearest blocked cell in a dense occupancy array;
/// infinity when there is none.
double clearance(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& c);

/// clearance() of every cell at once (dense Indexer order): the exact Euclidean distance
/// transform of Felzenszwalb and Huttenlocher ("Distance transforms of sampled functions",
/// Theory of Computing 8, 2012), one pass per axis, periodic axes wrapped. Linear in the number
/// of cells, where clearance() of every cell of a path on an open map is cubic in its size.
/// `threads` > 1: each axis' lines shared among that many OpenMP threads (the same values).
std::vector<double> clearances(const Shape& shape, std::span<const std::uint8_t> blocked, int threads = 1);

}  // namespace binn::lattice

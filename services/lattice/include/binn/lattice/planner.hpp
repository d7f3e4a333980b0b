#pragma once
/// Static planning facade: settle the landscape for one target, then follow eq. (2.8).
/// What `binn plan` runs; the dynamic scene driver comes with the model-family work.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "binn/lattice/neighbourhood.hpp"
#include "binn/lattice/model.hpp"
#include "binn/lattice/threads.hpp"

namespace binn::lattice {

/// Number type of the activity.
enum class Precision { Float, Double };
const char* to_string(Precision p);
/// @throws ParameterError listing the allowed names.
Precision precision_from_string(const std::string& s);

struct PlanOptions {
  ModelParams model{};
  NeighbourhoodSpec neighbourhood{};
  std::optional<CarSpec> car;  ///< set: plan with the car's motion primitives (ch. 5) instead
  Precision precision{Precision::Double};  ///< docs/numerics.md: float underflows past ~60 cells
  /// The landscape is settled when no neuron changes by more than tolerance·|ξ| in one
  /// steady-state iteration.
  double tolerance{1e-6};
  /// Iteration cap; 0 = 20 × (sum of the lattice's sizes) + 100.
  int max_iterations{0};
  int threads{1};
  /// Start settling from presolve_steady() (binn/lattice/presolve.hpp: about a dozen ordered
  /// sweeps instead of as many Jacobi iterations as the map is deep) where the network
  /// qualifies — double precision, a 2-D lattice, the shunting model; the Jacobi iterations
  /// that follow decide as before when it is settled. false: Jacobi from rest, the thesis' settle.
  /// With threads >= 2 it runs on two threads where a second core is free (the adaptive policy
  /// asks /proc/stat; fixed and timed always), the same landscape bit for bit.
  bool presolve{true};
  NetworkThreadPolicy thread_policy{NetworkThreadPolicy::Adaptive};  ///< Network::set_threads' policy
  /// Called after every steady-state iteration: the iteration (1, 2, …), the cap, and how
  /// many neurons still changed by more than the tolerance (0: settled). For progress reports.
  std::function<void(int iteration, int cap, std::size_t changing)> on_iteration;
  /// Called after every presolve sweep (PlanOptions::presolve): the sweep (1, 2, …) and its
  /// largest relative change. For progress reports (on two threads from either, one call at a
  /// time, in order).
  std::function<void(int sweep, double change)> on_presolve_sweep;

  /// @throws ParameterError naming the field and range.
  void validate() const;
};

struct PlanResult {
  bool reached{false};
  std::vector<Cell> path;     ///< start … last cell reached
  double length{0.0};         ///< Σ metric distance of the moves
  int steps{0};               ///< moves made
  int iterations{0};          ///< steady-state iterations until settled (after the presolve's sweeps)
  int presolve_sweeps{0};     ///< the presolve's Gauss–Seidel sweeps (0: not used, PlanOptions::presolve)
  bool settled{false};
  double start_activity{0.0}; ///< ξ at the start once settled: how far above underflow the query is
  /// ln of the start's activity (Network::log_activity): below the number type's range the far
  /// field still carries it; −∞ where the activity is zero.
  double start_log_activity{0.0};
  double min_clearance{0.0};  ///< distance from the path to the nearest obstacle cell (inf: none)
  double mean_clearance{0.0}; ///< the path's cells' distance to the nearest obstacle cell, averaged (inf: none)
  double settle_ms{0.0};      ///< wall time to settle the landscape
  double plan_ms{0.0};        ///< wall time of the whole query (settle + path)
  std::string outcome;        ///< "reached", or why not ("stalled at (x,y)")
};

/// Plans from start to goal on a static occupancy grid (dense, non-zero = blocked).
/// @throws ParameterError for invalid options, a start/goal outside the lattice or blocked.
PlanResult plan(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                const Cell& goal, const PlanOptions& options);

}  // namespace binn::lattice

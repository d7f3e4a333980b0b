#pragma once
/// A fast start for settling: eq. (2.7)'s steady state on a static 2-D map, reached in about a
/// dozen ordered sweeps instead of as many Jacobi iterations as the map is deep (issue 21
/// target 1, docs/performance.md "Time to a settled landscape").
///
/// Jacobi (and any sweep in a fixed order) needs about one iteration per cell of distance: far
/// from the target the activity is a product of per-cell decay ratios, and a relative error
/// there is only removed where it reaches the target. The presolve iterates on those ratios:
///   1. one label-setting pass sets every reachable cell in decreasing activity (a bucket
///      queue, like Dijkstra's with −ln ξ for the distance), each from its already-set
///      neighbours plus a one-step estimate of the ones still to come;
///   2. Gauss–Seidel sweeps in that order, along the tree in which each cell's parent is the
///      set neighbour of largest input w_ij ξ_j: when a cell changes, every cell below it in the
///      tree is taken as scaled with it (read through its nearest updated ancestor), and the
///      connections to its own descendants are solved with it (implicitly), so a correction
///      reaches the whole subtree in one sweep and a relative error does not have to travel to
///      the target cell by cell.
/// Every sweep solves eq. (2.7)'s steady state cell by cell, so the fixed point is Jacobi's;
/// the caller then runs Network::step(kSteadyStep, tolerance) as before, whose stopping rule
/// decides when it is settled (one step, when the presolve has converged).

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "binn/lattice/model.hpp"
#include "binn/lattice/neighbourhood.hpp"
#include "binn/lattice/shape.hpp"

namespace binn::lattice {

struct PresolveResult {
  bool used{false};             ///< false: the network does not qualify (why_not says why)
  int sweeps{0};                ///< Gauss–Seidel sweeps after the label-setting pass
  double max_change{0.0};       ///< largest relative change of the last sweep
  std::string why_not;
  std::vector<double> activity; ///< dense (Indexer order), for Network::set_activity
};

/// The steady state of eq. (2.7) for these obstacles (dense, non-zero = blocked) and targets,
/// to a relative change per sweep of at most `tolerance`. Qualifies: a 2-D lattice without
/// periodic axes, an isotropic neighbourhood, the shunting model (Model::Shunting), and
/// parameters with B²·Σw < D·E (an obstacle's activity can never turn positive); otherwise
/// used = false and nothing is computed. Also used = false when the landscape reaches below
/// min_activity (where the number type needs the far field: docs/numerics.md); the label-setting
/// pass stops as soon as it gets there. on_sweep (if set) is called after every sweep with the
/// sweep's number and its largest relative change (for progress reports; on two threads from
/// either, one call at a time, in order; an exception from it leaves presolve_steady() once
/// both threads are done). threads >= 2: two threads, as a pipeline of passes
/// over the label-setting order (the same landscape bit for bit as one thread's). Its arrays
/// are kept per calling thread for the next call (about 120 bytes a cell of the map, 250 with
/// two threads; freed and allocated again, they cost a plan ~1,000 page faults).
PresolveResult presolve_steady(const Shape& shape, std::span<const std::uint8_t> blocked, std::span<const Cell> targets,
                               const ModelParams& params, const Neighbourhood& nb, double tolerance,
                               double min_activity = 1e-250, const std::function<void(int, double)>& on_sweep = {},
                               int threads = 1);

}  // namespace binn::lattice

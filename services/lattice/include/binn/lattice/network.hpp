#pragma once
/// The shunting neural lattice, eq. (2.7)/(4.1), with external inputs eq. (2.4).

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "binn/lattice/isa.hpp"
#include "binn/lattice/neighbourhood.hpp"
#include "binn/lattice/shape.hpp"
#include "binn/lattice/model.hpp"
#include "binn/lattice/threads.hpp"

namespace binn::lattice {

/// Result of the next-move rule, eq. (2.8).
struct Move {
  Cell to{};          ///< the chosen cell (== from when staying)
  int offset{-1};     ///< index into Neighbourhood::offsets(), -1 when staying
  bool stay() const { return offset < 0; }
};

/// h for Network::step() meaning "infinitely long step": the update jumps to the
/// equilibrium of each neuron for its current inputs (a contraction when the gain is < 1).
inline constexpr double kSteadyStep = std::numeric_limits<double>::infinity();

template <class T>
class NetworkCore;  // the engine: src/network_core.hpp, internal to binn::lattice

/// A lattice of shunting neurons. T is the number type of the activity (float or double).
///
/// Buffers are padded with ghost cells (Indexer's memory order, axis 0 fastest) so the
/// lateral sum reads neighbours without bounds checks; periodic axes copy their ghosts
/// after each step, non-periodic ghosts stay at zero activity.
template <class T>
class Network {
 public:
  /// @throws ParameterError when parameters are invalid or the gain is super-critical.
  Network(const Shape& shape, const ModelParams& params, const NeighbourhoodSpec& spec = {});
  /// With a prepared neighbourhood (e.g. Neighbourhood::car()).
  Network(const Shape& shape, const ModelParams& params, Neighbourhood nb);
  Network(const Network& o);  ///< a deep copy
  Network(Network&& o) noexcept;  ///< a moved-from network may only be assigned to or destroyed
  Network& operator=(const Network& o);
  Network& operator=(Network&& o) noexcept;
  ~Network();

  const Shape& shape() const;
  const Neighbourhood& neighbourhood() const;
  const ModelParams& params() const;
  /// Gain of the linearised far field (ModelParams::gain).
  double gain() const;

  // --- external input, eq. (2.4) --------------------------------------------------
  /// Marks every cell from a dense occupancy array (Indexer order, pad 0; non-zero = obstacle).
  void set_obstacles(std::span<const std::uint8_t> blocked);
  void set_obstacle(const Cell& c, bool blocked);
  void set_target(const Cell& c, bool target);
  void clear_targets();
  bool blocked(const Cell& c) const;
  bool target(const Cell& c) const;

  // --- dynamics ------------------------------------------------------------------------
  /// Advances the network by h time units with the default integrator: for frozen neighbour
  /// activity eq. (2.7) is linear in ξ_i, and the linearly-implicit (backward-Euler in ξ_i)
  /// update is a convex combination of ξ_i and its equilibrium, so ξ stays in [−D, B] for
  /// every h > 0. h = kSteadyStep jumps to the equilibrium (fixed-point iteration).
  /// @returns the number of neurons whose activity changed by more than rel_tol·|ξ| (0 if rel_tol < 0),
  /// the far field's cells included (ModelParams::far_field; settling, it waits for the kernels'
  /// fixed point and counts itself as one change pending until it has run).
  std::size_t step(double h, double rel_tol = -1.0);
  /// Number of OpenMP threads step() may use (>= 1). Adaptive (the default): each step runs
  /// with one thread or with n, whichever took less time lately, and with one while other
  /// work keeps the other cores busy (ThreadChooser; busy_other_cores(), from /proc/stat less
  /// this process's own CPU time, about every millisecond; the result is the same either way).
  /// Timed: by the times alone (where that load misleads). Fixed: always n.
  using ThreadPolicy = NetworkThreadPolicy;
  void set_threads(int n, ThreadPolicy policy = ThreadPolicy::Adaptive);
  int threads() const;
  /// The instruction-set level of this network's kernels (isa_in_use() when it was made).
  Isa isa() const;
  /// Neurons the kernels have updated so far (cells per step; fewer when settling a 2-D lattice
  /// with the 8-neighbourhood: only the columns next to the last step's changes, the same
  /// values bit for bit — a neuron whose inputs did not change keeps its value).
  std::uint64_t neuron_updates() const;
  /// The adaptive policy's record (steps run with one thread, with all).
  const ThreadChooser& thread_chooser() const;

  /// Right-hand side of the model's equation for a dense activity vector, computed cell by cell with
  /// explicit coordinates (the naive reference for the fast kernel, and RKF45's f).
  void derivative(std::span<const double> xi, std::span<double> dxi) const;

  // --- state --------------------------------------------------------------------------
  T activity(const Cell& c) const;
  std::vector<double> activity() const;            ///< dense snapshot
  /// ln of c's activity in the model's direction (ln ξ; ln(−ξ) for the inhibitory variants),
  /// carried below the number type's range by the far field (ModelParams::far_field); −∞ where
  /// the activity is zero or of the other sign. What next_move() compares.
  double log_activity(const Cell& c) const;
  void set_activity(std::span<const double> xi);    ///< dense; values are clamped to [−D, B]
  void reset();                                     ///< all activity to zero
  /// Puts cells at the resting level ξ = 0 (a cell just freed of an obstacle: binn's
  /// ModelParams::freed = Reset, docs/models.md). Their [ξ]^+ was 0 already, so only their own
  /// dynamics change: from 0 the lateral input raises them at once.
  void rest(std::span<const Cell> cells);

  // --- motion -------------------------------------------------------------------------
  /// True when the robot may move from c along offset k: the destination is inside the lattice
  /// (or wraps), is not an obstacle, and (unless corner cutting) every cell between is free.
  bool legal_move(const Cell& c, std::size_t k) const;
  /// Next-move rule, eq. (2.8): the legal neighbour of highest activity; ties go to the
  /// first in Neighbourhood order; stay when no legal neighbour is higher than c itself.
  /// Activities compare as the kernels hold them; where either is in the far field, by
  /// log_activity().
  /// Inhibitory variants descend instead, eq. (2.18). Max-lateral takes the neighbour whose
  /// connection delivers the strongest input, max_j w_ij ξ_j (docs/models.md), if it is higher.
  /// Shunting-clearance takes, of the higher neighbours, the one with the most ln ξ_j plus
  /// clearance_weight · min(clearance, clearance_cap) (docs/models.md).
  Move next_move(const Cell& c) const;
  /// Staying and every legal move from c, best first by the score next_move() uses (ties:
  /// staying first, then Neighbourhood order), so the first is next_move(c). The candidate
  /// order of the multi-robot rule (coordination.hpp).
  std::vector<Move> ranked_moves(const Cell& c) const;

 private:
  std::unique_ptr<NetworkCore<T>> core_;  // the buffers and kernels (src/network_core.hpp)
};
extern template class Network<float>;
extern template class Network<double>;

/// The engine's default number type; see docs/numerics.md for why.
using Real = double;

}  // namespace binn::lattice

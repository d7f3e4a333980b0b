#pragma once
/// The shunting neural lattice, eq. (2.7)/(4.1), with external inputs eq. (2.4).

#include <array>
#include <cstdint>
#include <limits>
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

  const Shape& shape() const { return shape_; }
  const Neighbourhood& neighbourhood() const { return nb_; }
  const ModelParams& params() const { return params_; }
  /// Gain of the linearised far field (ModelParams::gain).
  double gain() const;

  // --- external input, eq. (2.4) --------------------------------------------------
  /// Marks every cell from a dense occupancy array (Indexer order, pad 0; non-zero = obstacle).
  void set_obstacles(std::span<const std::uint8_t> blocked);
  void set_obstacle(const Cell& c, bool blocked);
  void set_target(const Cell& c, bool target);
  void clear_targets();
  bool blocked(const Cell& c) const { return blocked_[pix_.index(c)] != 0; }
  bool target(const Cell& c) const { return target_[pix_.index(c)] != 0; }

  // --- dynamics ------------------------------------------------------------------------
  /// Advances the network by h time units with the default integrator: for frozen neighbour
  /// activity eq. (2.7) is linear in ξ_i, and the linearly-implicit (backward-Euler in ξ_i)
  /// update is a convex combination of ξ_i and its equilibrium, so ξ stays in [−D, B] for
  /// every h > 0. h = kSteadyStep jumps to the equilibrium (fixed-point iteration).
  /// @returns the number of neurons whose activity changed by more than rel_tol·|ξ| (0 if rel_tol < 0).
  std::size_t step(double h, double rel_tol = -1.0);
  /// Number of OpenMP threads step() may use (>= 1). Adaptive (the default): each step runs
  /// with one thread or with n, whichever took less time lately (ThreadChooser; the result is
  /// the same either way). Fixed: always n.
  enum class ThreadPolicy { Adaptive, Fixed };
  void set_threads(int n, ThreadPolicy policy = ThreadPolicy::Adaptive);
  int threads() const { return threads_; }
  /// The instruction-set level of this network's kernels (isa_in_use() when it was made).
  Isa isa() const { return isa_; }
  /// The adaptive policy's record (steps run with one thread, with all).
  const ThreadChooser& thread_chooser() const { return chooser_; }

  /// Right-hand side of the model's equation for a dense activity vector, computed cell by cell with
  /// explicit coordinates (the naive reference for the fast kernel, and RKF45's f).
  void derivative(std::span<const double> xi, std::span<double> dxi) const;

  // --- state --------------------------------------------------------------------------
  T activity(const Cell& c) const { return xi_[pix_.index(c)]; }
  std::vector<double> activity() const;            ///< dense snapshot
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
  /// Inhibitory variants descend instead, eq. (2.18). Max-lateral takes the neighbour whose
  /// connection delivers the strongest input, max_j w_ij ξ_j (docs/models.md), if it is higher.
  Move next_move(const Cell& c) const;
  /// Staying and every legal move from c, best first by the score next_move() uses (ties:
  /// staying first, then Neighbourhood order), so the first is next_move(c). The candidate
  /// order of the multi-robot rule (coordination.hpp).
  std::vector<Move> ranked_moves(const Cell& c) const;

 private:
  void rebuild_irregular();
  // The step kernels, one instantiation per instruction-set level Level (kernel_x86_64::Tag,
  // kernel_v3::Tag, kernel_v4::Tag; src/network_kernels.inc, docs/portability.md).
  template <class Level>
  std::size_t step_models(bool steady, bool count, T h, T tol);
  template <class Level>
  T masked_max(std::uint32_t e) const;
  template <class Level>
  T masked_neg(std::uint32_t e) const;
  void init_neg();
  template <class Level>
  std::size_t step_box(bool steady, bool count, T h, T tol);
  template <class Level>
  std::size_t step_box_share(bool steady, bool count, T h, T tol, int t, int nt);
  template <class Level>
  T masked_lateral(std::uint32_t e) const;
  void prepare_scratch();  // the kernels' per-thread buffers, sized before a step
  std::uint32_t box_illegal(const Cell& c) const;
  std::uint32_t box_ghost(const Cell& c) const;
  void update_box_masks();
  template <class Level, class Lateral>
  std::size_t update(bool steady, bool count, std::int64_t base, std::int64_t n, Lateral&& lateral, T h, T tol);
  template <class V>
  void refresh_ghosts(std::vector<V>& buf) const;
  void rebuild_masks_full();
  void update_masks(const Cell& changed);
  bool fast_legal(std::int64_t pi, std::size_t pb, std::size_t k) const;
  std::int64_t padded(std::size_t dense) const;
  bool connection_legal(std::int64_t pi, std::size_t k) const;

  Shape shape_;
  ModelParams params_;
  Neighbourhood nb_;
  Indexer pix_;                     // padded indexer
  Indexer dix_;                     // dense indexer
  void init();
  double gain_min_distance() const;
  std::size_t plane_base(int z) const { return nb_.is_car() ? static_cast<std::size_t>(z) * nb_.size() : 0; }
  // Flat offsets (padded buffer) and weights of the neighbourhood, plane by plane for a car:
  // entry plane_base(z) + k is offset k of cells in heading plane z.
  std::vector<std::int64_t> off_;
  std::vector<T> w_;                // μ/d per offset, eq. (2.6)
  std::vector<T> xi_;               // activity ξ
  std::vector<T> pos_, pos_next_;   // [ξ]^+ (read by the lateral sum), double-buffered; empty when inplace_
  std::vector<T> neg_, neg_next_;   // [ξ − σ]^− (inhibitory channel), double-buffered; empty if unused
  bool has_pos_{true}, has_neg_{false};
  T neg_threshold_{0};              // σ of eq. (3.4); 0 for the inhibitory variants
  std::vector<T> input_;            // I of eq. (2.4)
  std::vector<std::int8_t> sign_;   // I / E ∈ {−1, 0, 1}, read by the box kernels
  void set_input(std::int64_t p);
  std::vector<std::uint8_t> blocked_, target_;  // padded; non-periodic ghosts are blocked
  // Cells whose connections are not all legal (corner cutting): CSR of legal offsets,
  // indexed per row so the row kernel can patch them.
  bool irregular_dirty_{true};
  // Per cell, a bit per offset whose connection is masked (when the neighbourhood has at most
  // 32 offsets): obstacle changes update only the cells next to them.
  bool use_masks_{false}, full_masks_{true};
  std::vector<std::uint32_t> mask_;                  // dense
  std::vector<Cell> dirty_;                          // cells whose occupancy changed
  std::vector<std::uint8_t> inside_;                 // padded: 1 inside the lattice (periodic ghosts too)
  std::vector<std::vector<std::int64_t>> between_flat_;  // per flat offset: padded flat offsets of its between cells
  std::vector<std::int64_t> irr_cell_;
  std::vector<std::uint32_t> irr_begin_;
  std::vector<std::uint32_t> irr_k_;  // flat indices into off_/w_
  std::vector<std::uint32_t> row_irr_;  // first irregular entry of each row
  Isa isa_{Isa::X86_64};  // the kernels' level, isa_in_use() when made
  int threads_{1};
  int active_threads_{1};  // this step's threads: threads_, or 1 when the chooser says so
  bool adaptive_{true};
  ThreadChooser chooser_{1};
  struct Scratch {
    std::vector<T> v, l, acc, p;
  };
  std::vector<Scratch> scratch_;  // per thread: step_box's planes and chunk, step_models' rows
  // Box neighbourhood (all 3^F − 1 offsets, |d_a| <= 1): the separable kernel applies.
  bool box_{false};
  // 3-D box kernel: ξ updated in place, [ξ]^+ taken where the stencils read it (no pos_
  // arrays: 24 instead of 40 bytes of memory traffic per update in double).
  bool inplace_{false};
  std::vector<T> irr_val_;  // 3-D box kernel: lateral sums of the masked cells, taken from old ξ
  // 3-D box kernel: masks in box order (bit (dz+1)·9 + (dy+1)·3 + dx+1 of offset (dx, dy, dz)),
  // so a masked cell's sum reads its 3×3×3 window as nine 4-wide rows with a weight row
  // chosen by three mask bits each (box_w_: row r, bits, lane), no connection lists.
  std::vector<std::uint32_t> irr_legal_;             // legal bits per masked cell
  std::array<std::uint32_t, 27> box_dependents_{};      // per window position: the positions it masks
  std::array<std::uint32_t, 72> box_row_dependents_{};  // row r, its 3 occupancy bits: the positions they mask
  std::array<std::uint32_t, 6> box_side_{};          // positions with d_a = −1 (2a) and +1 (2a + 1)
  std::array<std::int64_t, 9> box_row_{};            // padded offset of row (dz, dy)'s dx = −1 cell
  std::vector<T> box_w_;                             // 9 × 8 × 4 weights
  std::vector<std::uint32_t> stamp_;                 // dense: last upkeep round that recomputed it
  std::uint32_t stamp_round_{0};
  std::vector<Cell> touched_;                        // cells whose mask the upkeep recomputes
  T wx_{0}, wy_{0}, wz_{0}, wxy_{0}, wxz_{0}, wyz_{0}, wxyz_{0};  // μ/d per set of moved axes
};

extern template class Network<float>;
extern template class Network<double>;

/// The engine's default number type; see docs/numerics.md for why.
using Real = double;

}  // namespace binn::lattice

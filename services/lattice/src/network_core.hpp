#pragma once
// The engine of binn::lattice::Network<T> (issue 19: its kernels' 55 members and helpers out of
// the public header): the buffers, masks, ghosts and the step kernels, with every public
// operation's implementation. Internal to binn::lattice — src/network.cpp (buffers, masks,
// ghosts, dispatch and the next-move rule) and src/network_kernels.inc (the step kernels, one
// instantiation per instruction-set level); Network<T> forwards to it.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "binn/lattice/network.hpp"

namespace binn::lattice {

template <class T>
class NetworkCore {
 public:
  // Network<T>'s operations, one for one (documented in binn/lattice/network.hpp).
  NetworkCore(const Shape& shape, const ModelParams& params, const NeighbourhoodSpec& spec = {});
  NetworkCore(const Shape& shape, const ModelParams& params, Neighbourhood nb);
  const Shape& shape() const { return shape_; }
  const Neighbourhood& neighbourhood() const { return nb_; }
  const ModelParams& params() const { return params_; }
  double gain() const;
  void set_obstacles(std::span<const std::uint8_t> blocked);
  void set_obstacle(const Cell& c, bool blocked);
  void set_target(const Cell& c, bool target);
  void clear_targets();
  bool blocked(const Cell& c) const { return blocked_[pix_.index(c)] != 0; }
  bool target(const Cell& c) const { return target_[pix_.index(c)] != 0; }
  std::size_t step(double h, double rel_tol);
  using ThreadPolicy = NetworkThreadPolicy;
  void set_threads(int n, ThreadPolicy policy);
  int threads() const { return threads_; }
  Isa isa() const { return isa_; }
  const ThreadChooser& thread_chooser() const { return chooser_; }
  std::uint64_t neuron_updates() const { return updates_; }
  void derivative(std::span<const double> xi, std::span<double> dxi) const;
  T activity(const Cell& c) const { return xi_[pix_.index(c)]; }
  std::vector<double> activity() const;
  void set_activity(std::span<const double> xi);
  void reset();
  void rest(std::span<const Cell> cells);
  bool legal_move(const Cell& c, std::size_t k) const;
  Move next_move(const Cell& c) const;
  std::vector<Move> ranked_moves(const Cell& c) const;
  // shunting-clearance: its ranked moves, and the clearance field they read (built lazily
  // after an occupancy change; dense, in lattice steps).
  std::vector<Move> clearance_moves(const Cell& c) const;
  void update_clearance() const;
  mutable std::vector<std::uint16_t> clear_;
  mutable bool clear_dirty_{true};
  // shunting-margin (docs/models.md): κ_i of each padded cell, the share of its lateral
  // excitation that inhibits it (margin·(B/D)·ramp of its clearance), and ln(1 − margin·ramp),
  // its far-field factor; rebuilt from the clearance field after an occupancy change.
  void update_margin() const;
  mutable std::vector<T> kap_;
  mutable std::vector<double> far_lnk_;
  mutable bool margin_dirty_{true};
  mutable bool margin_far_stale_{false};
  double log_activity(const Cell& c) const;

  // --- the far field (binn's, ModelParams::far_field; src/network_far.cpp, docs/numerics.md
  // "Reach at any distance"): below τ_lo the activity's magnitude is carried as its logarithm.
  enum Zone : std::uint8_t { kZoneFar = 0, kZoneEdge = 1, kZoneNear = 2, kZoneNeg = 3, kZoneUnknown = 4 };
  void init_far();
  std::size_t far_update(bool steady, double h, double tol, bool count, bool all_rows);  // before the kernels
  void far_zones();  // phase A, after them
  void far_forget(std::int64_t p);  // its zone unknown: classified at the next step
  void far_touch(std::int64_t p);   // its input changed: its row is classified at the next step
  void far_touch_all();
  void far_forget_all();
  std::size_t far_row(int y, int z) const {  // the padded row of cells (·, y, z): index of the per-row ranges
    return static_cast<std::size_t>(y + pix_.pad(1)) + static_cast<std::size_t>(pix_.extent(1)) * (z + pix_.pad(2));
  }
  std::size_t far_row(std::int64_t p) const {  // the padded row of padded cell p (far_row(y, z) of its y, z)
    return static_cast<std::size_t>(p / pix_.stride(1));
  }

  T far_signal(std::int64_t q) const;  // [sξ_q]^+ as the lateral sums read it (ghosts included)
  double far_level(std::int64_t q) const;  // ℓ_q: ln [sξ_q]^+, the far value below τ_lo
  bool far_legal(std::int64_t p, std::size_t pb, std::size_t k) const;
  struct Rank {  // next-move comparison key: the magnitude sξ (times w for max-lateral) and its log
    double l;
    T v;
    bool lin;  // compare v (both near: exactly today's rule); otherwise l
  };
  Rank rank(std::int64_t p, T w) const;
  static bool higher(const Rank& a, const Rank& b) {
    if (a.lin && b.lin) return a.v > b.v;
    return a.l != b.l ? a.l > b.l : a.v > b.v;
  }
  bool far_{false};
  T far_sign_{1};                  // s: 1 for the models that climb, −1 for those that descend (eq. 2.18)
  T far_lo_{0}, far_hi_{0};        // τ_lo, τ_hi
  double far_ls_{0}, far_lhc_{0}, far_l1ha_{0};  // ln(c/a); ln(h·c), ln(1 + h·a) of the step's h
  double far_c_{1}, far_a_{1};     // the far-field update ξ' = (ξ + h·c·L)/(1 + h·a)
  bool far_max_{false};            // max-lateral: L is a max
  std::vector<double> ly_;         // padded: ln(sξ) of far cells, −∞ elsewhere
  std::vector<std::uint8_t> zone_; // padded
  std::vector<double> lnw_;        // ln w per flat offset
  std::vector<std::int32_t> row_lo_, row_hi_, src_lo_, src_hi_;  // per padded row: x ranges
  std::vector<std::int32_t> zone_lo_, zone_hi_;  // per padded row: x range (unpadded) of its far, edge or unknown cells
  // Per padded row: quiet (no activity in the model's direction, nothing below τ_hi) at this
  // pass and at the last; an input changed or a zone reset since its last classification.
  std::vector<std::uint8_t> far_quiet_, far_quiet_prev_, far_touch_;
  bool quiet_rows_{false};  // quiet rows may be skipped (no inhibitory spread)
  struct FarWork {  // per thread of the far update: its Jacobi updates, a cell's terms
    std::vector<std::pair<std::int64_t, double>> updates;
    std::vector<double> terms;
  };
  std::vector<FarWork> far_work_;
  std::uint64_t far_sweeps_{0};
  std::size_t kernel_changed_{0};  // the kernels' count at the last step (settling: the far field waits)
  // Settling on a 2-D box lattice (step_box, docs/performance.md "Time to a settled landscape"):
  // per row, the columns whose [ξ]^+ changed at the last step (lo > hi: none). A neuron whose
  // inputs did not change keeps its value bit for bit, so the next step updates only the
  // columns next to a change; the buffer being written then already holds the others' values.
  std::vector<int> act_lo_, act_hi_, act_next_lo_, act_next_hi_;
  bool act_valid_{false};  // false: every column of every row (after any other write)
  bool track_{false};      // this step is tracked
  std::uint64_t updates_{0};  // neuron updates by the kernels so far (Network::neuron_updates)
  bool far_deferred_{false};
  bool far_steady_{true};  // this step settles (h = ∞)
  bool far_sources_{true};  // the last far_zones() found a source in some row
  std::size_t far_zone_passes_{0};
  std::size_t far_edge_cells_{0};  // cells in [τ_lo, τ_hi) at the last far_zones(): the near field feeds a far one
  std::uint64_t irr_version_{0}, far_irr_version_{~std::uint64_t{0}};
  std::vector<std::int32_t> far_irr_;  // padded: index into irr_cell_ of an irregular cell, −1 otherwise
  std::vector<std::int64_t> far_irr_set_;  // the cells far_irr_ marks

  // --- the kernels and their state (private to the engine: src/network.cpp, network_kernels.inc)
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
  // f(dense index, padded index, z) for every cell in dense order, row by row (padded()'s
  // divisions per cell were a millisecond of a 256 × 256 network's set-up).
  template <class F>
  void each_cell(F&& f) const {
    const int n0 = shape_.size(0), n1 = shape_.size(1), n2 = shape_.size(2);
    std::size_t i = 0;
    for (int z = 0; z < n2; ++z)
      for (int y = 0; y < n1; ++y) {
        const std::int64_t row = pix_.index({0, y, z});  // axis 0 has stride 1
        for (int x = 0; x < n0; ++x, ++i) f(i, row + x, z);
      }
  }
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
  bool by_load_{true};  // the adaptive policy also samples the computer's load
  int cores_{1};        // usable_cores() when the threads were set
  std::chrono::steady_clock::time_point sampled_{};  // the last load sample
  ThreadChooser chooser_{1};
  struct Scratch {
    std::vector<T> v, l, acc, p;
    std::int64_t tracked{0};  // neurons the tracked settle updated this step (this thread's rows)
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


// Periodic axes: copies each ghost layer of `buf` (padded) from the cells it stands for.
template <class T>
template <class V>
void NetworkCore<T>::refresh_ghosts(std::vector<V>& buf) const {
  // Memory order x, y, z (x fastest): along axis a the ghost layers of one "outer" index
  // (the axes above a) are contiguous blocks of p·stride(a) values, copied whole.
  for (int a = 0; a < shape_.axes(); ++a) {
    if (!shape_.axis(a).periodic || pix_.pad(a) == 0) continue;
    const int p = pix_.pad(a), n = shape_.size(a);
    const std::int64_t sa = pix_.stride(a), block = p * sa;
    const std::int64_t outer_stride = sa * pix_.extent(a);  // = stride(a + 1)
    std::int64_t outers = 1;
    for (int b = a + 1; b < kMaxAxes; ++b) outers *= pix_.extent(b);
    for (std::int64_t o = 0; o < outers; ++o) {
      V* line = buf.data() + o * outer_stride;
      std::copy(line + n * sa, line + n * sa + block, line);                  // low ghosts ← last cells
      std::copy(line + p * sa, line + p * sa + block, line + (p + n) * sa);  // high ghosts ← first cells
    }
  }
}

extern template class NetworkCore<float>;
extern template class NetworkCore<double>;

}  // namespace binn::lattice

// binn::lattice::Network's engine (NetworkCore, src/network_core.hpp): the padded buffers and
// their set-up, the external inputs of eq. (2.4), the step's dispatch to the kernels of the
// CPU's level (src/network_kernels.inc), the naive derivative, the next-move rule eq. (2.8),
// and Network<T>'s forwarding to it. The connection masks are in src/network_masks.cpp.
#include "binn/lattice/network.hpp"
#include "network_core.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#if (defined(__AVX512F__) && defined(__AVX512VL__)) || defined(__BMI2__)
#include <immintrin.h>
#endif

#include "binn/lattice/error.hpp"
#include "kernels.hpp"

namespace binn::lattice {

template <class T>
NetworkCore<T>::NetworkCore(const Shape& shape, const ModelParams& params, const NeighbourhoodSpec& spec)
    : shape_(shape), params_(params), nb_(shape, spec) {
  init();
}

template <class T>
NetworkCore<T>::NetworkCore(const Shape& shape, const ModelParams& params, Neighbourhood nb)
    : shape_(shape), params_(params), nb_(std::move(nb)) {
  if (nb_.is_car() && (shape_.axes() != 3 || shape_.size(2) != nb_.planes()))
    throw ParameterError("car neighbourhood built for another lattice");
  init();
}

template <class T>
void NetworkCore<T>::init() {
  isa_ = isa_in_use();
  const double d_min = gain_min_distance();
  params_.validate_gain(nb_.inverse_distance_sum(), nb_.size(), d_min);
  pix_ = Indexer(shape_, nb_.reach());
  dix_ = Indexer(shape_);
  for (int z = 0; z < nb_.planes(); ++z)
    for (const auto& o : nb_.offsets(z)) {
      off_.push_back(pix_.offset(o.delta));
      w_.push_back(static_cast<T>(connection_weight(params_, o.distance)));
    }
  const Model m = params_.model;
  has_neg_ = m == Model::ShuntingInhibitory || m == Model::AdditiveInhibitory || m == Model::Safety ||
             m == Model::SafetyAdditive;
  has_pos_ = m != Model::ShuntingInhibitory && m != Model::AdditiveInhibitory;
  neg_threshold_ = (m == Model::Safety || m == Model::SafetyAdditive) ? T(params_.sigma) : T(0);
  const std::size_t n = pix_.total();
  xi_.assign(n, T(0));
  pos_.assign(n, T(0));
  pos_next_.assign(n, T(0));
  if (has_neg_) {
    neg_.assign(n, T(0));
    neg_next_.assign(n, T(0));
  }
  input_.assign(n, T(0));
  sign_.assign(n, 0);
  target_.assign(n, 0);
  blocked_.assign(n, 1);  // ghosts of non-periodic axes count as blocked
  each_cell([&](std::size_t, std::int64_t p, int) { blocked_[p] = 0; });
  refresh_ghosts(pos_);
  if (has_neg_) init_neg();
  const auto reach = nb_.reach();
  const int F = shape_.axes();
  box_ = dynamics_of(m) == Model::Shunting && !nb_.is_car() && ((F == 2 && nb_.size() == 8 && reach[0] == 1 && reach[1] == 1) ||
         (F == 3 && nb_.size() == 26 && reach[0] == 1 && reach[1] == 1 && reach[2] == 1));
  inplace_ = box_ && F == 3;
  if (inplace_) {  // [ξ]^+ is not stored
    std::vector<T>().swap(pos_);
    std::vector<T>().swap(pos_next_);
  }
  if (box_) {
    auto w = [&](int bx, int by, int bz) {
      for (std::size_t k = 0; k < nb_.size(); ++k)
        if (nb_.offsets()[k].delta == Cell{bx, by, bz}) return w_[k];
      return T(0);
    };
    wx_ = w(1, 0, 0); wy_ = w(0, 1, 0); wxy_ = w(1, 1, 0);
    wz_ = w(0, 0, 1); wxz_ = w(1, 0, 1); wyz_ = w(0, 1, 1); wxyz_ = w(1, 1, 1);
  }
  if (inplace_) {
    auto pos = [](int dx, int dy, int dz) { return (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1); };
    std::uint32_t dependents[27] = {};  // per position b: the positions whose connection b lies between
    for (int q = 0; q < 27; ++q) {  // the cells between 0 and d, as Neighbourhood's `between`
      const int d[3] = {q % 3 - 1, q / 3 % 3 - 1, q / 9 - 1};
      for (int bz = std::min(0, d[2]); bz <= std::max(0, d[2]); ++bz)
        for (int by = std::min(0, d[1]); by <= std::max(0, d[1]); ++by)
          for (int bx = std::min(0, d[0]); bx <= std::max(0, d[0]); ++bx) {
            const int b = pos(bx, by, bz);
            if (b != 13 && b != q) dependents[b] |= 1u << q;
          }
      for (int a = 0; a < 3; ++a)
        if (d[a] != 0) box_side_[static_cast<std::size_t>(2 * a + (d[a] > 0))] |= 1u << q;
    }
    std::copy(std::begin(dependents), std::end(dependents), box_dependents_.begin());
    for (int r = 0; r < 9; ++r)  // per row of the window and its 3 occupancy bits: the masked positions
      for (int bits = 0; bits < 8; ++bits)
        for (int b = 0; b < 3; ++b)
          if ((bits >> b) & 1) box_row_dependents_[static_cast<std::size_t>(r * 8 + bits)] |= dependents[3 * r + b];
    box_w_.assign(9 * 8 * 4, T(0));
    for (int r = 0; r < 9; ++r) {
      const int dy = r % 3 - 1, dz = r / 3 - 1;
      box_row_[static_cast<std::size_t>(r)] = pix_.offset({-1, dy, dz});
      for (int bits = 0; bits < 8; ++bits)
        for (int lane = 0; lane < 3; ++lane)
          if ((bits >> lane) & 1) {
            const int moved = (lane != 1) + (dy != 0) * 2 + (dz != 0) * 4;  // x, y, z bits
            const T wt[8] = {T(0), wx_, wy_, wxy_, wz_, wxz_, wyz_, wxyz_};
            box_w_[static_cast<std::size_t>((r * 8 + bits) * 4 + lane)] = wt[moved];
          }
    }
    stamp_.assign(dix_.total(), 0);
    xi_.resize(n + 4, T(0));  // slack: a masked cell's last 4-wide row read ends 1 past the lattice
    blocked_.resize(n + 4, 0);  // and box_illegal()'s 4-byte row reads
  }
  row_irr_.assign(static_cast<std::size_t>(shape_.size(1)) * shape_.size(2) + 1, 0);
  use_masks_ = nb_.size() <= 32 && !nb_.spec().corner_cutting;
  if (use_masks_) {
    inside_.assign(pix_.total(), 0);
    each_cell([&](std::size_t, std::int64_t p, int) { inside_[p] = 1; });
    refresh_ghosts(inside_);
    for (int z = 0; z < nb_.planes(); ++z)
      for (const auto& o : nb_.offsets(z)) {
        between_flat_.emplace_back();
        for (const auto& bc : o.between) between_flat_.back().push_back(pix_.offset(bc));
      }
  }
  init_far();
}

template <class T>
std::int64_t NetworkCore<T>::padded(std::size_t dense) const {
  return pix_.index(dix_.cell(static_cast<std::int64_t>(dense)));
}

template <class T>
void NetworkCore<T>::set_threads(int n, ThreadPolicy policy) {
  if (n < 1 || n > 1024) throw ParameterError("threads = " + std::to_string(n) + ": must be in [1, 1024]");
  threads_ = n;
  active_threads_ = n;
  adaptive_ = policy != ThreadPolicy::Fixed;
  by_load_ = policy == ThreadPolicy::Adaptive;
  cores_ = usable_cores();
  chooser_ = ThreadChooser(n);
  sampled_ = {};
}

template <class T>
void NetworkCore<T>::set_obstacles(std::span<const std::uint8_t> blocked) {
  if (blocked.size() != dix_.total())
    throw ParameterError("obstacles: " + std::to_string(blocked.size()) + " cells given, lattice has " +
                         std::to_string(dix_.total()));
  each_cell([&](std::size_t i, std::int64_t p, int) {
    blocked_[p] = blocked[i] ? 1 : 0;
    set_input(p);
  });
  far_touch_all();
  irregular_dirty_ = true;
  full_masks_ = true;
  dirty_.clear();
  clear_dirty_ = true;
  margin_dirty_ = true;
}

template <class T>
void NetworkCore<T>::set_obstacle(const Cell& c, bool b) {
  if (!shape_.contains(c)) throw ParameterError("obstacle cell outside the lattice");
  const auto p = pix_.index(c);
  if ((blocked_[p] != 0) == b) return;
  blocked_[p] = b ? 1 : 0;
  set_input(p);
  far_touch(p);
  irregular_dirty_ = true;
  clear_dirty_ = true;
  margin_dirty_ = true;
  if (use_masks_ && !full_masks_) dirty_.push_back(c);
}

template <class T>
void NetworkCore<T>::set_target(const Cell& c, bool t) {
  if (!shape_.contains(c)) throw ParameterError("target cell outside the lattice");
  const auto p = pix_.index(c);
  target_[p] = t ? 1 : 0;
  set_input(p);
  far_touch(p);
}

// eq. (2.4): I = E at a target, −E at an obstacle, 0 elsewhere; the box kernels read its
// sign (one byte instead of a T per neuron: 7 of the 24 bytes of traffic per update in double).
template <class T>
void NetworkCore<T>::set_input(std::int64_t p) {
  const std::int8_t sign = target_[p] ? 1 : (blocked_[p] ? -1 : 0);
  input_[p] = T(sign) * T(params_.E);
  sign_[p] = sign;
  act_valid_ = false;
}

template <class T>
void NetworkCore<T>::clear_targets() {
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    const auto p = padded(i);
    if (target_[p]) set_target(dix_.cell(static_cast<std::int64_t>(i)), false);
  }
}

// The kernels' per-thread buffers (they allocate nothing themselves, network_kernels.inc):
// box kernel: per thread of the step, the 3-D planes (V in four slots, L in two, [ξ]^+ of one;
// kept between steps: a fresh allocation per step cost page faults that were a third of the
// step time) and a chunk of rows; row kernel: per thread, a row of each lateral signal.
template <class T>
void NetworkCore<T>::prepare_scratch() {
  const int n0 = shape_.size(0);
  const int units = shape_.axes() == 3 ? shape_.size(2) : shape_.size(1);
  const int threads = box_ ? std::max(1, std::min(active_threads_, units)) : std::max(1, active_threads_);
  if (scratch_.size() < static_cast<std::size_t>(threads)) scratch_.resize(static_cast<std::size_t>(threads));
  const bool has_z = shape_.axes() == 3;
  const std::int64_t s1 = pix_.stride(1);
  const std::size_t plane = has_z ? static_cast<std::size_t>(pix_.stride(2)) : pix_.total();
  const std::size_t chunk = static_cast<std::size_t>(std::max<std::int64_t>(1, 4096 / s1) * s1);
  for (int t = 0; t < threads; ++t) {
    Scratch& sc = scratch_[static_cast<std::size_t>(t)];
    if (box_) {
      if (has_z && sc.v.size() != 4 * plane) {
        sc.v.assign(4 * plane, T(0));
        sc.l.assign(2 * plane, T(0));
        sc.p.assign(plane, T(0));
      }
      if (sc.acc.size() < chunk) sc.acc.assign(chunk, T(0));
    } else {
      if (has_pos_ && sc.acc.size() < static_cast<std::size_t>(n0)) sc.acc.assign(static_cast<std::size_t>(n0), T(0));
      if (has_neg_ && sc.l.size() < static_cast<std::size_t>(n0)) sc.l.assign(static_cast<std::size_t>(n0), T(0));
    }
  }
}

template <class T>
std::size_t NetworkCore<T>::step(double h, double rel_tol) {
  if (!(h > 0.0)) throw ParameterError("step h = " + std::to_string(h) + ": must be > 0");
  if (irregular_dirty_) rebuild_irregular();
  if (params_.model == Model::ShuntingMargin && margin_dirty_) update_margin();
  if (margin_far_stale_) {  // every far cell's constant may have changed
    far_touch_all();
    margin_far_stale_ = false;
  }
  const bool steady = std::isinf(h);
  const T hh = steady ? T(0) : T(h);
  const T tol = T(std::max(rel_tol, 0.0));
  const bool count = rel_tol >= 0.0;
  if (inplace_ && irr_val_.size() < irr_cell_.size()) irr_val_.resize(irr_cell_.size());
  const bool choose = adaptive_ && threads_ > 1;
  std::chrono::steady_clock::time_point t0;
  if (choose) {
    t0 = std::chrono::steady_clock::now();
    if (by_load_ && t0 - sampled_ >= std::chrono::milliseconds(1)) {
      chooser_.load(busy_other_cores(), cores_);  // the computer's load (this process's own work not counted)
      sampled_ = t0;
      t0 = std::chrono::steady_clock::now();  // the sample is not the step's time
    }
    active_threads_ = chooser_.next();
  }
  prepare_scratch();
  // The far field's update reads the activity before this step, as the kernels do
  // (network_far.cpp); its zones and sources follow the kernels' new values. Settling (steady,
  // counted): the far field is a function of the near field's fixed point, so it waits — zones
  // and all — until the kernels report no change, then settles by Gauss–Seidel sweeps (the same
  // fixed point; sweeping every far cell at each of the kernels' iterations cost 7× their time).
  const bool defer = far_ && steady && count && kernel_changed_ > 0;
  far_steady_ = steady;
  std::size_t changed = defer ? 0 : far_update(steady, h, rel_tol, count, far_deferred_);
  far_deferred_ = defer;
  // Settling a 2-D box lattice: only the columns next to the last step's changes (the same
  // values bit for bit, network_core.hpp act_lo_).
  track_ = steady && count && box_ && !inplace_ && shape_.axes() == 2 && !shape_.axis(0).periodic &&
           !shape_.axis(1).periodic;
  if (track_ && act_lo_.size() != static_cast<std::size_t>(shape_.size(1))) {
    for (auto* v : {&act_lo_, &act_hi_, &act_next_lo_, &act_next_hi_}) v->assign(static_cast<std::size_t>(shape_.size(1)), 0);
    act_valid_ = false;
  }
  std::size_t kernel = 0;
  switch (isa_) {  // the kernels of this network's instruction-set level (docs/portability.md)
#if BINN_KERNELS_X86
    case Isa::V4:
      kernel = box_ ? step_box<kernel_v4::Tag>(steady, count, hh, tol) : step_models<kernel_v4::Tag>(steady, count, hh, tol);
      break;
    case Isa::V3:
      kernel = box_ ? step_box<kernel_v3::Tag>(steady, count, hh, tol) : step_models<kernel_v3::Tag>(steady, count, hh, tol);
      break;
#endif
    default:
      kernel = box_ ? step_box<kernel_x86_64::Tag>(steady, count, hh, tol)
                    : step_models<kernel_x86_64::Tag>(steady, count, hh, tol);
  }
  if (track_) {
    act_lo_.swap(act_next_lo_);
    act_hi_.swap(act_next_hi_);
    for (auto& sc : scratch_) updates_ += static_cast<std::uint64_t>(std::exchange(sc.tracked, 0));
  } else {
    updates_ += dix_.total();
  }
  act_valid_ = track_;
  if (choose) chooser_.took(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (inplace_) {
    refresh_ghosts(xi_);
  } else {
    refresh_ghosts(pos_next_);
    pos_.swap(pos_next_);
    if (has_neg_) {
      refresh_ghosts(neg_next_);
      neg_.swap(neg_next_);
    }
  }
  kernel_changed_ = kernel;
  if (far_ && steady && count && kernel > 0) return changed + kernel;  // the next step waits too
  far_zones();
  if (defer && (far_edge_cells_ > 0 || far_sources_)) ++changed;  // pending: the far field settles from the next step
  return changed + kernel;
}

template <class T>
double NetworkCore<T>::gain_min_distance() const {
  double d_min = std::numeric_limits<double>::infinity();
  for (int z = 0; z < nb_.planes(); ++z)
    for (const auto& o : nb_.offsets(z)) d_min = std::min(d_min, o.distance);
  return d_min;
}

template <class T>
double NetworkCore<T>::gain() const {
  return params_.gain(nb_.inverse_distance_sum(), nb_.size(), gain_min_distance());
}

template <class T>
void NetworkCore<T>::init_neg() {
  each_cell([&](std::size_t, std::int64_t p, int) { neg_[p] = std::max(neg_threshold_ - xi_[p], T(0)); });
  refresh_ghosts(neg_);
}

// The equations as printed, cell by cell with explicit coordinates: the naive reference for
// the kernels (which use the a, b form) and RKF45's right-hand side.
template <class T>
void NetworkCore<T>::derivative(std::span<const double> xi, std::span<double> dxi) const {
  BINN_ASSERT(xi.size() == dix_.total() && dxi.size() == dix_.total());
  const ModelParams& P = params_;
  const double A = P.A, B = P.B, D = P.D;
  const double sigma = static_cast<double>(neg_threshold_);
  auto plus = [](double a) { return std::max(a, 0.0); };
  auto minus = [](double a) { return std::max(-a, 0.0); };
  if (P.model == Model::ShuntingMargin && margin_dirty_) update_margin();
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    const Cell c = dix_.cell(static_cast<std::int64_t>(i));
    const auto pi = pix_.index(c);
    const double I = static_cast<double>(input_[pi]);
    double ep = 0.0, en = 0.0, emax = 0.0;  // Σ w [ξ_j]^+, Σ w [ξ_j − σ]^−, max w [ξ_j]^+
    for (std::size_t k = 0; k < nb_.size(); ++k) {
      const Offset& o = nb_.offsets(c[2])[k];
      const Cell j = shifted(shape_, c, o.delta);
      if (!shape_.contains(j) || !connection_legal(pi, k)) continue;
      const double w = connection_weight(P, o.distance);
      const double x = xi[dix_.index(j)];
      ep += w * plus(x);
      en += w * minus(x - sigma);
      emax = std::max(emax, w * plus(x));
    }
    const double x = xi[i];
    double d = 0.0;
    switch (P.model) {
      case Model::Shunting:
      case Model::ShuntingClearance: d = -A * x + (B - x) * (plus(I) + ep) - (D + x) * minus(I); break;  // (2.7)
      case Model::ShuntingInhibitory: {  // (2.17), J = −I
        const double J = -I;
        d = -A * x + (B - x) * plus(J) - (D + x) * (minus(J) + en);
        break;
      }
      case Model::Additive: d = -A * x + I + ep; break;           // (2.23)
      case Model::AdditiveInhibitory: d = -A * x - I - en; break;  // (2.28), lateral sign as in docs/models.md
      case Model::Safety:                                          // (3.4), v = β w (3.3)
        d = -A * x + (B - x) * (plus(I) + ep) - (D + x) * (minus(I) + P.beta * en);
        break;
      case Model::SafetyAdditive: d = -A * x + I + ep - P.beta * en; break;  // (3.11)
      case Model::Glasius: {  // (2.33) with g of (2.35)
        const double u = I + ep;
        d = -x + (u < 0 ? 0.0 : (u <= 1 ? P.gamma * u : 1.0));
        break;
      }
      case Model::GlasiusContinuous: {  // (2.33) with g continuous at γa = 1 (docs/models.md)
        const double u = I + ep;
        d = -x + (u < 0 ? 0.0 : std::min(P.gamma * u, 1.0));
        break;
      }
      case Model::MaxLateral: d = -A * x + (B - x) * plus(I) - (D + x) * minus(I) + A * emax; break;
      case Model::ShuntingMargin:  // binn's: (2.7) with the inhibition κ_i Σ w [ξ_j]^+ (docs/models.md)
        d = -A * x + (B - x) * (plus(I) + ep) - (D + x) * (minus(I) + static_cast<double>(kap_[pi]) * ep);
        break;
    }
    dxi[i] = d;
  }
}

template <class T>
std::vector<double> NetworkCore<T>::activity() const {
  std::vector<double> out(dix_.total());
  each_cell([&](std::size_t i, std::int64_t p, int) { out[i] = static_cast<double>(xi_[p]); });
  return out;
}

template <class T>
void NetworkCore<T>::rest(std::span<const Cell> cells) {
  if (cells.empty()) return;
  for (const auto& c : cells) {
    if (!shape_.contains(c)) throw ParameterError("rest: cell outside the lattice");
    const auto p = pix_.index(c);
    xi_[static_cast<std::size_t>(p)] = T(0);
    if (!inplace_) pos_[static_cast<std::size_t>(p)] = T(0);
    far_forget(p);
  }
  refresh_ghosts(xi_);
  if (has_neg_) init_neg();
  act_valid_ = false;
}

template <class T>
void NetworkCore<T>::set_activity(std::span<const double> xi) {
  if (xi.size() != dix_.total()) throw ParameterError("activity: wrong number of cells");
  const bool clamp = bounded(params_.model);
  each_cell([&](std::size_t i, std::int64_t p, int) {
    const T v = T(clamp ? std::clamp(xi[i], -params_.D, params_.B) : xi[i]);
    xi_[p] = v;
    if (!inplace_) pos_[p] = std::max(v, T(0));
  });
  refresh_ghosts(inplace_ ? xi_ : pos_);
  if (has_neg_) init_neg();
  far_forget_all();
  act_valid_ = false;
}

template <class T>
void NetworkCore<T>::reset() {
  std::fill(xi_.begin(), xi_.end(), T(0));
  std::fill(pos_.begin(), pos_.end(), T(0));
  if (has_neg_) init_neg();
  far_forget_all();
  act_valid_ = false;
}

template <class T>
bool NetworkCore<T>::legal_move(const Cell& c, std::size_t k) const {
  const auto& o = nb_.offsets(c[2])[k];
  const Cell j = shifted(shape_, c, o.delta);
  if (!shape_.contains(j) || blocked_[pix_.index(j)]) return false;
  return between_clear(shape_, c, o, nb_.spec().corner_cutting,
                       [&](const Cell& m) { return blocked_[pix_.index(m)] != 0; });
}

// Eq. (2.8) (descent, eq. 2.18, for the inhibitory variants: the magnitude sξ climbs either
// way). Cells compare by activity as the kernels hold it; a far cell (the far field,
// network_far.cpp) by the logarithm it carries, so the rule is unchanged wherever the activity
// is representable.
template <class T>
Move NetworkCore<T>::next_move(const Cell& c) const {
  if (params_.model == Model::ShuntingClearance) return clearance_moves(c).front();
  const bool weighted = params_.model == Model::MaxLateral;       // max_j w_ij ξ_j
  Move best{c, -1};
  Rank best_v{}, best_score{};
  for (std::size_t k = 0; k < nb_.size(); ++k) {
    if (!legal_move(c, k)) continue;
    const Cell j = shifted(shape_, c, nb_.offsets(c[2])[k].delta);
    const auto pj = pix_.index(j);
    const Rank v = rank(pj, T(1));
    const Rank score = weighted ? rank(pj, w_[plane_base(c[2]) + k]) : v;
    if (best.offset < 0 || higher(score, best_score)) {  // strict: ties keep the earlier offset
      best = {j, static_cast<int>(k)};
      best_v = v;
      best_score = score;
    }
  }
  if (best.offset < 0 || !higher(best_v, rank(pix_.index(c), T(1)))) return {c, -1};  // eq. (2.8), stay
  return best;
}

template <class T>
std::vector<Move> NetworkCore<T>::ranked_moves(const Cell& c) const {
  if (params_.model == Model::ShuntingClearance) return clearance_moves(c);
  const bool weighted = params_.model == Model::MaxLateral;
  struct Scored {
    Move m;
    Rank score, v;  // next_move's score and the raw activity it compares with staying
  };
  std::vector<Scored> moves;
  for (std::size_t k = 0; k < nb_.size(); ++k) {
    if (!legal_move(c, k)) continue;
    const Cell j = shifted(shape_, c, nb_.offsets(c[2])[k].delta);
    const auto pj = pix_.index(j);
    const Rank v = rank(pj, T(1));
    moves.push_back({{j, static_cast<int>(k)}, weighted ? rank(pj, w_[plane_base(c[2]) + k]) : v, v});
  }
  std::stable_sort(moves.begin(), moves.end(), [](const Scored& a, const Scored& b) { return higher(a.score, b.score); });
  // Staying goes before the first move that is not strictly better than it (eq. 2.8).
  const Rank here = rank(pix_.index(c), T(1));
  std::vector<Move> out;
  bool stay_placed = false;
  for (const auto& s : moves) {
    if (!stay_placed && !higher(s.v, here)) {
      out.push_back({c, -1});
      stay_placed = true;
    }
    out.push_back(s.m);
  }
  if (!stay_placed) out.push_back({c, -1});
  return out;
}

template class NetworkCore<float>;
template class NetworkCore<double>;

// shunting-clearance (binn's, docs/models.md): the C-space clearance of every cell, in lattice
// steps to the nearest blocked cell or non-periodic edge (one step in any axis or any
// combination of axes counts 1: a multi-source breadth-first search), recomputed after the
// occupancy changed.
template <class T>
void NetworkCore<T>::update_clearance() const {
  const std::size_t n = dix_.total();
  const int F = shape_.axes();
  constexpr std::uint16_t kFar = std::numeric_limits<std::uint16_t>::max();
  clear_.assign(n, kFar);
  std::vector<std::size_t> frontier, next;
  for (std::size_t i = 0; i < n; ++i) {
    const Cell c = dix_.cell(static_cast<std::int64_t>(i));
    if (blocked_[padded(i)]) {
      clear_[i] = 0;
      frontier.push_back(i);
      continue;
    }
    int edge = kFar;  // steps to just outside a non-periodic edge
    for (int a = 0; a < F; ++a)
      if (!shape_.axis(a).periodic) edge = std::min({edge, c[a] + 1, shape_.size(a) - c[a]});
    clear_[i] = static_cast<std::uint16_t>(edge);
  }
  // Offsets of the unit box: every combination of −1, 0, +1 per axis but the centre.
  std::vector<Cell> box;
  for (int dz = F > 2 ? -1 : 0; dz <= (F > 2 ? 1 : 0); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) box.push_back(Cell{dx, dy, dz});
  for (std::uint16_t d = 0; !frontier.empty(); ++d) {
    next.clear();
    for (const std::size_t i : frontier) {
      const Cell c = dix_.cell(static_cast<std::int64_t>(i));
      for (const Cell& o : box) {
        const Cell j = shape_.wrap(Cell{c[0] + o[0], c[1] + o[1], c[2] + o[2]});
        if (!shape_.contains(j)) continue;
        const auto q = static_cast<std::size_t>(dix_.index(j));
        if (clear_[q] > d + 1) {
          clear_[q] = static_cast<std::uint16_t>(d + 1);
          next.push_back(q);
        }
      }
    }
    frontier.swap(next);
  }
  clear_dirty_ = false;
}

// shunting-margin (binn's, docs/models.md): κ_i = margin·(B/D)·ramp(c_i), ramp(c) = max(0,
// 1 − (c − 1)/clearance_cap) of the cell's clearance c in lattice steps (1: it touches an
// obstacle or a non-periodic edge), so its steady numerator B·S − D·κ_i·S = B·S·(1 −
// margin·ramp) stays positive: a cell next to an obstacle is damped, never a wall.
template <class T>
void NetworkCore<T>::update_margin() const {
  if (clear_dirty_) update_clearance();
  kap_.assign(pix_.total(), T(0));
  far_lnk_.assign(pix_.total(), 0.0);
  const double cap = params_.clearance_cap;
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    const double c = clear_[i];
    if (c < 1) continue;  // blocked
    const double ramp = std::max(0.0, 1.0 - (c - 1.0) / cap);
    const auto p = padded(i);
    kap_[p] = static_cast<T>(params_.margin * params_.B / params_.D * ramp);
    far_lnk_[p] = std::log1p(-params_.margin * ramp);
  }
  margin_dirty_ = false;
  margin_far_stale_ = true;  // step() wakes the far field
}

// shunting-clearance's next-move rule: of the legal neighbours whose activity is higher than
// here (so the walk climbs the shunting landscape as eq. 2.8's does, and ends at the target
// wherever that one does), the one with the highest ln ξ_j + weight · min(clearance_j, cap);
// ties keep the earlier offset. Ranked: those moves best first, staying, then the others by
// activity (the coordination rule's candidate order).
template <class T>
std::vector<Move> NetworkCore<T>::clearance_moves(const Cell& c) const {
  if (clear_dirty_) update_clearance();
  const Rank here = rank(pix_.index(c), T(1));
  struct Scored {
    Move m;
    double score;
    Rank v;
  };
  std::vector<Scored> up, rest;
  for (std::size_t k = 0; k < nb_.size(); ++k) {
    if (!legal_move(c, k)) continue;
    const Cell j = shifted(shape_, c, nb_.offsets(c[2])[k].delta);
    const Rank v = rank(pix_.index(j), T(1));
    if (higher(v, here)) {
      const double room = std::min<double>(clear_[static_cast<std::size_t>(dix_.index(j))], params_.clearance_cap);
      up.push_back({{j, static_cast<int>(k)}, v.l + params_.clearance_weight * room, v});  // v.l = ln ξ_j
    } else {
      rest.push_back({{j, static_cast<int>(k)}, 0.0, v});
    }
  }
  std::stable_sort(up.begin(), up.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
  std::stable_sort(rest.begin(), rest.end(), [](const Scored& a, const Scored& b) { return higher(a.v, b.v); });
  std::vector<Move> out;
  for (const auto& s : up) out.push_back(s.m);
  out.push_back({c, -1});
  for (const auto& s : rest) out.push_back(s.m);
  return out;
}

// --- Network<T>: the public face, forwarding to its engine ------------------------------
template <class T>
Network<T>::Network(const Shape& shape, const ModelParams& params, const NeighbourhoodSpec& spec)
    : core_(std::make_unique<NetworkCore<T>>(shape, params, spec)) {}
template <class T>
Network<T>::Network(const Shape& shape, const ModelParams& params, Neighbourhood nb)
    : core_(std::make_unique<NetworkCore<T>>(shape, params, std::move(nb))) {}
template <class T>
Network<T>::Network(const Network& o) : core_(std::make_unique<NetworkCore<T>>(*o.core_)) {}
template <class T>
Network<T>::Network(Network&& o) noexcept = default;
template <class T>
Network<T>& Network<T>::operator=(const Network& o) {
  if (this != &o) core_ = std::make_unique<NetworkCore<T>>(*o.core_);
  return *this;
}
template <class T>
Network<T>& Network<T>::operator=(Network&& o) noexcept = default;
template <class T>
Network<T>::~Network() = default;

template <class T> const Shape& Network<T>::shape() const { return core_->shape(); }
template <class T> const Neighbourhood& Network<T>::neighbourhood() const { return core_->neighbourhood(); }
template <class T> const ModelParams& Network<T>::params() const { return core_->params(); }
template <class T> double Network<T>::gain() const { return core_->gain(); }
template <class T> void Network<T>::set_obstacles(std::span<const std::uint8_t> blocked) { core_->set_obstacles(blocked); }
template <class T> void Network<T>::set_obstacle(const Cell& c, bool blocked) { core_->set_obstacle(c, blocked); }
template <class T> void Network<T>::set_target(const Cell& c, bool target) { core_->set_target(c, target); }
template <class T> void Network<T>::clear_targets() { core_->clear_targets(); }
template <class T> bool Network<T>::blocked(const Cell& c) const { return core_->blocked(c); }
template <class T> bool Network<T>::target(const Cell& c) const { return core_->target(c); }
template <class T> std::size_t Network<T>::step(double h, double rel_tol) { return core_->step(h, rel_tol); }
template <class T> void Network<T>::set_threads(int n, ThreadPolicy policy) { core_->set_threads(n, policy); }
template <class T> int Network<T>::threads() const { return core_->threads(); }
template <class T> std::uint64_t Network<T>::neuron_updates() const { return core_->neuron_updates(); }
template <class T> Isa Network<T>::isa() const { return core_->isa(); }
template <class T> const ThreadChooser& Network<T>::thread_chooser() const { return core_->thread_chooser(); }
template <class T>
void Network<T>::derivative(std::span<const double> xi, std::span<double> dxi) const {
  core_->derivative(xi, dxi);
}
template <class T> T Network<T>::activity(const Cell& c) const { return core_->activity(c); }
template <class T> std::vector<double> Network<T>::activity() const { return core_->activity(); }
template <class T> void Network<T>::set_activity(std::span<const double> xi) { core_->set_activity(xi); }
template <class T> void Network<T>::reset() { core_->reset(); }
template <class T> void Network<T>::rest(std::span<const Cell> cells) { core_->rest(cells); }
template <class T> double Network<T>::log_activity(const Cell& c) const { return core_->log_activity(c); }
template <class T> bool Network<T>::legal_move(const Cell& c, std::size_t k) const { return core_->legal_move(c, k); }
template <class T> Move Network<T>::next_move(const Cell& c) const { return core_->next_move(c); }
template <class T> std::vector<Move> Network<T>::ranked_moves(const Cell& c) const { return core_->ranked_moves(c); }

template class Network<float>;
template class Network<double>;

}  // namespace binn::lattice

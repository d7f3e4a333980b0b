// The far field of binn::lattice::Network (binn's, ModelParams::far_field; docs/numerics.md
// "Reach at any distance"): where the activity is too small for the number type, its magnitude
// is carried as a logarithm, so the landscape stays ordered however far the target is.
//
// Far from a target, with no external input and no inhibition, every model's update is
// (eq. 2.7, 2.17, 2.23, 2.28, 3.4, 3.11, 2.33 and max-lateral, linearised at ξ ≈ 0; the kernels'
// linearly-implicit step, network_kernels.inc)
//   m' = (m + h·c·L) / (1 + h·a),   L = Σ_j w_ij [m_j]^+  (max-lateral: max_j w_ij [m_j]^+),
// with m = s·ξ the activity in the model's direction (s = −1 for the inhibitory variants, whose
// target is a valley) and c, a the model's constants (shunting: c = B, a = A). In logs,
// y = ln m, that is
//   y' = lse(y, ln(h·c) + Λ) − ln(1 + h·a),   Λ = lse_j(ln w_ij + y_j)   (steady: y = ln(c/a) + Λ),
// which cannot underflow. The kernels stay as they are: after each step every cell is classified
// by the kernels' new value (far_zones: near, edge [τ_lo, τ_hi), far below τ_lo, negative); at
// the next step, before the kernels, the far cells take this update from their neighbours' logs
// (ln of the kernels' value above τ_lo; far_update). τ_lo is far above the smallest normal, so
// the kernels' values are exact down to it; above it nothing changes, so the thesis' landscape
// and transient are untouched wherever they are representable. Finite h: Jacobi like the
// kernels, so a wave still spreads one cell per step. Settling (h = ∞): the far field waits for
// the kernels' fixed point (Network::step), then Gauss–Seidel in alternating order.
//
// Work: only the rows within reach of a change (a far cell that changed by more than
// kPropagate, a cell that changed zone, or a cell of the edge band, whose kernel value feeds
// far cells); a row with no far or edge cell costs one vectorised scan (at finite h every 8th
// step).
#include "network_core.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <limits>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPropagate = 1e-9;  // a far change below this (relative) does not wake its neighbours
// Settling's Gauss–Seidel sweeps over-relax (SOR) a far cell's change by kOver once it is a
// refinement (below kOverBelow in ln ξ), never to or above its highest neighbour: the same fixed
// point, about half the sweeps on 2-D lattices (docs/numerics.md "Reach at any distance").
// Larger changes — a cell's first value, or one still far from its neighbours' — are taken as
// they are: over-relaxed, they overshoot by whole units of ln ξ.
constexpr double kOver = 1.25, kOverBelow = 1.0;

template <class T>
struct FarBounds;
template <>
struct FarBounds<float> {  // smallest normal 1.2e-38
  static constexpr float lo = 1e-30f, hi = 1e-18f;
};
template <>
struct FarBounds<double> {  // smallest normal 2.2e-308
  static constexpr double lo = 1e-280, hi = 1e-268;
};

// e^x for −708 <= x <= 0, relative error < 1e-14: x = k ln 2 + r, |r| <= ln 2 / 2, a
// degree-11 Taylor polynomial in r, 2^k from the exponent bits. Branch-free, so the loop over a
// cell's connections vectorises (std::exp per connection was two thirds of the far update).
inline double exp_nonpositive(double x) {
  constexpr double kRound = 6755399441055744.0;  // 1.5·2^52: adding it rounds to an integer
  const double k = (x * 1.4426950408889634 + kRound) - kRound;
  const double r = (x - k * 0.693145751953125) - k * 1.4286068203094173e-06;  // ln 2 in two parts
  double p = 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k: k + 1023 in the low bits of 2^52 + k + 1023, shifted into the exponent field (no
  // double-to-integer conversion, which SSE2 has no packed form of).
  const auto e = std::bit_cast<std::uint64_t>(k + (1023.0 + 4503599627370496.0)) << 52;
  return p * std::bit_cast<double>(e);
}

int size_or_1(const Shape& s, int a) { return a < s.axes() ? s.size(a) : 1; }
bool periodic(const Shape& s, int a) { return a < s.axes() && s.axis(a).periodic; }

// f(y2, z2) for every row within ry rows and rz planes of row (y, z), periodic axes wrapped,
// until one returns false (then false).
template <class F>
bool each_row_within(const Shape& s, int y, int z, int ry, int rz, F&& f) {
  const int ny = size_or_1(s, 1), nz = size_or_1(s, 2);
  for (int dz = -rz; dz <= rz; ++dz) {
    int z2 = z + dz;
    if (z2 < 0 || z2 >= nz) {
      if (!periodic(s, 2)) continue;
      z2 = (z2 % nz + nz) % nz;
    }
    for (int dy = -ry; dy <= ry; ++dy) {
      int y2 = y + dy;
      if (y2 < 0 || y2 >= ny) {
        if (!periodic(s, 1)) continue;
        y2 = (y2 % ny + ny) % ny;
      }
      if (!f(y2, z2)) return false;
    }
  }
  return true;
}

}  // namespace

template <class T>
void NetworkCore<T>::init_far() {
  far_sign_ = descends(params_.model) ? T(-1) : T(1);
  far_ = params_.far_field;
  if (!far_) return;
  far_lo_ = FarBounds<T>::lo;
  far_hi_ = FarBounds<T>::hi;
  const ModelParams& P = params_;
  switch (dynamics_of(P.model)) {  // c and a of m' = (m + h·c·L)/(1 + h·a) at ξ ≈ 0, no input
    case Model::Shunting: far_c_ = P.B, far_a_ = P.A; break;             // eq. (2.7)
    case Model::ShuntingInhibitory: far_c_ = P.D, far_a_ = P.A; break;   // eq. (2.17), m = −ξ
    case Model::Additive:                                                 // eq. (2.23)
    case Model::AdditiveInhibitory:                                       // eq. (2.28), m = −ξ
    case Model::SafetyAdditive: far_c_ = 1.0, far_a_ = P.A; break;        // eq. (3.11), no inhibition
    case Model::Safety: far_c_ = P.B, far_a_ = P.A; break;                // eq. (3.4), no inhibition
    case Model::Glasius:                                                  // eq. (2.33), g = γu near 0
    case Model::GlasiusContinuous: far_c_ = P.gamma, far_a_ = 1.0; break;
    case Model::MaxLateral: far_c_ = P.A, far_a_ = P.A, far_max_ = true; break;
    case Model::ShuntingMargin: far_c_ = P.B, far_a_ = P.A; break;  // times 1 − margin·ramp_i per cell (far_lnk_)
    default: throw ParameterError("far field: no far-field update for this model");
  }
  far_ls_ = std::log(far_c_ / far_a_);
  lnw_.clear();
  for (int z = 0; z < nb_.planes(); ++z)
    for (const auto& o : nb_.offsets(z)) lnw_.push_back(std::log(connection_weight(P, o.distance)));
  ly_.assign(pix_.total(), -kInf);
  zone_.assign(pix_.total(), kZoneFar);  // ξ = 0 everywhere: far, with no value yet
  const std::size_t rows = static_cast<std::size_t>(pix_.extent(1)) * pix_.extent(2);
  row_lo_.assign(rows, INT_MAX);
  row_hi_.assign(rows, INT_MIN);
  src_lo_.assign(rows, INT_MAX);
  src_hi_.assign(rows, INT_MIN);
  zone_lo_.assign(rows, 0);  // every cell starts far (ξ = 0)
  zone_hi_.assign(rows, size_or_1(shape_, 0) - 1);
  far_quiet_.assign(rows, 0);
  far_quiet_prev_.assign(rows, 0);
  far_touch_.assign(rows, 1);
  quiet_rows_ = !has_neg_;
}

template <class T>
void NetworkCore<T>::far_forget_all() {
  if (!far_) return;
  std::fill(zone_.begin(), zone_.end(), kZoneUnknown);
  std::fill(zone_lo_.begin(), zone_lo_.end(), 0);
  std::fill(zone_hi_.begin(), zone_hi_.end(), size_or_1(shape_, 0) - 1);
  std::fill(far_touch_.begin(), far_touch_.end(), 1);
}

template <class T>
void NetworkCore<T>::far_forget(std::int64_t p) {
  if (!far_) return;
  zone_[static_cast<std::size_t>(p)] = kZoneUnknown;
  const std::size_t R = far_row(p);
  const int x = static_cast<int>(p % pix_.stride(1)) - pix_.pad(0);
  zone_lo_[R] = std::min(zone_lo_[R], x), zone_hi_[R] = std::max(zone_hi_[R], x);
  far_touch_[R] = 1;
}

template <class T>
void NetworkCore<T>::far_touch_all() {
  std::fill(far_touch_.begin(), far_touch_.end(), 1);
}

template <class T>
void NetworkCore<T>::far_touch(std::int64_t p) {
  if (!far_ || far_touch_.empty()) return;
  far_touch_[far_row(p)] = 1;
}

template <class T>
T NetworkCore<T>::far_signal(std::int64_t q) const {
  const auto i = static_cast<std::size_t>(q);
  if (inplace_) return std::max(xi_[i], T(0));
  return far_sign_ > T(0) ? pos_[i] : neg_[i];
}

template <class T>
double NetworkCore<T>::far_level(std::int64_t q) const {
  const T s = far_signal(q);
  return s >= far_lo_ ? std::log(static_cast<double>(s)) : ly_[static_cast<std::size_t>(q)];
}

template <class T>
bool NetworkCore<T>::far_legal(std::int64_t p, std::size_t pb, std::size_t k) const {
  return use_masks_ ? fast_legal(p, pb, k) : connection_legal(p, k);
}

template <class T>
std::size_t NetworkCore<T>::far_update(bool steady, double h, double tol, bool count, bool all_rows) {
  if (!far_ || (!far_sources_ && !all_rows)) return 0;  // nothing changed near a far cell
  if (!steady) {
    far_lhc_ = std::log(h * far_c_);
    far_l1ha_ = std::log1p(h * far_a_);
  }
  const int nx = size_or_1(shape_, 0), ny = size_or_1(shape_, 1), nz = size_or_1(shape_, 2);
  const int pad0 = pix_.pad(0);
  const auto row_of = [&](int y, int z) { return far_row(y, z); };
  const auto row_start = [&](int y, int z) { return pix_.index({0, y, z}) - pad0; };  // + padded x
  // The far cells within reach of a source (far_zones()) take the log-form update. Jacobi, as
  // the kernels: it runs before them, so every read is of the values before this step, and
  // its own updates are applied after the pass.
  const auto reach = nb_.reach();
  const int rx = reach[0], ry = shape_.axes() > 1 ? reach[1] : 0, rz = shape_.axes() > 2 ? reach[2] : 0;
  if (far_irr_version_ != irr_version_ || far_irr_.empty()) {  // the cells with a masked connection
    if (far_irr_.empty()) far_irr_.assign(pix_.total(), -1);
    for (const auto q : far_irr_set_) far_irr_[static_cast<std::size_t>(q)] = -1;
    far_irr_set_.assign(irr_cell_.begin(), irr_cell_.end());
    for (std::size_t i = 0; i < far_irr_set_.size(); ++i) far_irr_[static_cast<std::size_t>(far_irr_set_[i])] = static_cast<std::int32_t>(i);
    far_irr_version_ = irr_version_;
  }
  const std::size_t K = nb_.size();
  const double* lnk = far_lnk_.empty() ? nullptr : far_lnk_.data();
  // Steady (the fixed point only, no transient to keep): Gauss–Seidel, in place, rows and cells
  // in alternating order, each change widening the range at once, one thread. Finite h: Jacobi,
  // rows on the step's threads (each reads the values before the pass and writes its own row's
  // range and its own list of updates: the same result for any thread count).
  const bool gs = steady;
  const bool fwd = !gs || (far_sweeps_++ % 2 == 0);
  const int rows = ny * nz;
  const int nt = gs ? 1 : std::max(1, std::min(active_threads_, rows));
  if (far_work_.size() < static_cast<std::size_t>(nt)) far_work_.resize(static_cast<std::size_t>(nt));
  for (int i = 0; i < nt; ++i) {
    auto& w = far_work_[static_cast<std::size_t>(i)];
    if (w.terms.size() < K) w.terms.resize(K);
    w.updates.clear();
  }
  std::fill(row_lo_.begin(), row_lo_.end(), INT_MAX);
  std::fill(row_hi_.begin(), row_hi_.end(), INT_MIN);
  const auto row_pass = [&](int ri, FarWork& w) -> std::size_t {
    std::size_t changed = 0;
    double* t = w.terms.data();
    const int r = fwd ? ri : rows - 1 - ri, z = r / ny, y = r % ny;
    int alo = INT_MAX, ahi = INT_MIN;
    each_row_within(shape_, y, z, ry, rz, [&](int y2, int z2) {
      const std::size_t R2 = row_of(y2, z2);
      alo = std::min(alo, src_lo_[R2]), ahi = std::max(ahi, src_hi_[R2]);
      if (gs) alo = std::min(alo, row_lo_[R2]), ahi = std::max(ahi, row_hi_[R2]);  // this sweep's
      return true;
    });
    if (all_rows) alo = pad0, ahi = pad0 + nx - 1;  // after waiting: everything may have moved
    if (alo > ahi) return changed;
    if (periodic(shape_, 0)) alo = pad0, ahi = pad0 + nx - 1;
    else alo = std::max(pad0, alo - rx), ahi = std::min(pad0 + nx - 1, ahi + rx);
    const std::int64_t rs = row_start(y, z);
    const std::size_t pb = plane_base(z), R = row_of(y, z);
    const int xmin = pad0, xmax = pad0 + nx - 1;
    for (int px = fwd ? alo : ahi; fwd ? px <= ahi : px >= alo; px += fwd ? 1 : -1) {
      const std::int64_t p = rs + px;
      const auto pu = static_cast<std::size_t>(p);
      if (zone_[pu] != kZoneFar || input_[pu] != T(0)) continue;
      double m = -kInf, hi = -kInf;  // hi: the highest legal neighbour's ln
      if (far_irr_[pu] < 0) {  // every connection legal
        for (std::size_t k = 0; k < K; ++k) {
          const double lv = far_level(p + off_[pb + k]);
          t[k] = lnw_[pb + k] + lv;
          m = std::max(m, t[k]), hi = std::max(hi, lv);
        }
      } else {
        for (std::size_t k = 0; k < K; ++k) {
          const double lv = far_legal(p, pb, k) ? far_level(p + off_[pb + k]) : -kInf;
          t[k] = lnw_[pb + k] + lv;
          m = std::max(m, t[k]), hi = std::max(hi, lv);
        }
      }
      double L = m;  // max-lateral: the max itself
      if (m > -kInf && !far_max_) {
        for (std::size_t k = 0; k < K; ++k) t[k] = std::max(t[k] - m, -708.0);  // e^−708 ≈ 0: no term is −∞
        for (std::size_t k = 0; k < K; ++k) t[k] = exp_nonpositive(t[k]);  // vectorised
        double sum = 0;
        for (std::size_t k = 0; k < K; ++k) sum += t[k];
        L = m + std::log(sum);
      }
      const double yo = ly_[pu];
      if (lnk) L += lnk[pu];  // shunting-margin: c = B·(1 − margin·ramp_i)
      double yn;
      if (steady) {
        yn = far_ls_ + L;
        // Over-relaxed, but kept below the highest neighbour (the plain value is: yn ≤ ln g + hi
        // with the gain g < 1), so the climb of eq. (2.8) never stalls even mid-settle.
        if (yo > -kInf && std::abs(yn - yo) < kOverBelow) yn = std::min(yo + kOver * (yn - yo), 0.5 * (yn + hi));
      } else {
        const double u = far_lhc_ + L, mx = std::max(yo, u);
        yn = mx > -kInf ? mx + std::log1p(std::exp(std::min(yo, u) - mx)) - far_l1ha_ : -kInf;
      }
      const bool fo = yo > -kInf, fn = yn > -kInf;
      const double d = fo != fn ? kInf : (fn ? std::abs(yn - yo) : 0.0);
      if (d == 0.0) continue;
      if (gs) ly_[pu] = yn;
      else w.updates.push_back({p, yn});
      if (count && d > tol) ++changed;
      if (d > kPropagate) {
        row_lo_[R] = std::min(row_lo_[R], px), row_hi_[R] = std::max(row_hi_[R], px);
        if (gs && fwd) ahi = std::max(ahi, std::min(xmax, px + rx));
        if (gs && !fwd) alo = std::min(alo, std::max(xmin, px - rx));
      }
    }
    return changed;
  };
  std::size_t changed = 0;
  if (nt == 1) {
    for (int ri = 0; ri < rows; ++ri) changed += row_pass(ri, far_work_[0]);
  } else {
#pragma omp parallel for num_threads(nt) schedule(dynamic, 16) reduction(+ : changed)
    for (int ri = 0; ri < rows; ++ri) changed += row_pass(ri, far_work_[static_cast<std::size_t>(omp_get_thread_num())]);
  }
  bool updated = false;
  for (int i = 0; i < nt; ++i)
    for (const auto& [p, y] : far_work_[static_cast<std::size_t>(i)].updates) {
      ly_[static_cast<std::size_t>(p)] = y;
      updated = true;
    }
  if (gs || updated) refresh_ghosts(ly_);
  return changed;
}

template <class T>
void NetworkCore<T>::far_zones() {
  if (!far_) return;
  const int nx = size_or_1(shape_, 0), ny = size_or_1(shape_, 1), nz = size_or_1(shape_, 2);
  const int pad0 = pix_.pad(0);
  const auto row_of = [&](int y, int z) { return far_row(y, z); };
  const auto row_start = [&](int y, int z) { return pix_.index({0, y, z}) - pad0; };  // + padded x
  const T s = far_sign_, lo = far_lo_, hi = far_hi_;

  // Each cell's zone from its new value; the next update's sources: zone changes, the edge
  // band, and the far changes of the update just made. Per row, only the cells that can be far
  // or edge are classified: the whole row when a cell is below τ_hi in magnitude now (one
  // vectorised scan), else those that were far, edge or unknown at the last pass
  // (zone_lo_/zone_hi_); any other cell is near or negative either way (zone_ may then be stale
  // between those two, which nothing reads).
  ++far_zone_passes_;
  far_quiet_prev_.swap(far_quiet_);
  const auto reach = nb_.reach();
  const int ry = shape_.axes() > 1 ? reach[1] : 0, rz = shape_.axes() > 2 ? reach[2] : 0;
  // Every row within reach of row (y, z) quiet at the last pass: no activity can have come in.
  const auto calm = [&](int y, int z) {
    return each_row_within(shape_, y, z, ry, rz, [&](int y2, int z2) { return far_quiet_prev_[row_of(y2, z2)] != 0; });
  };
  // Rows are independent here (each writes its own cells and ranges): with the step's threads.
  const auto zone_row = [&](int y, int z, std::size_t& edge_cells, bool& sources) {
    const std::size_t R = row_of(y, z);
    const std::int64_t rs = row_start(y, z) + pad0;
    int slo = row_lo_[R], shi = row_hi_[R];
    const T* xv = xi_.data() + rs;
    far_quiet_[R] = 0;
    // A quiet row (below) whose neighbour rows were all quiet too: nothing can have reached it
    // since — not even a value to scan for.
    if (quiet_rows_ && !far_steady_ && !far_touch_[R] && slo > shi && calm(y, z)) {
      far_quiet_[R] = 1;
      src_lo_[R] = slo, src_hi_[R] = shi;
      return;
    }
    // A row with no far or edge cell is rescanned every 8th step at finite h (staggered): a
    // cell falls at most a factor (1 + h·a) per step, so it is seen long before it crosses
    // τ_hi/τ_lo = 1e12; settling (steady) scans every row every step.
    if (!far_steady_ && zone_lo_[R] > zone_hi_[R] && (R + far_zone_passes_) % 8 != 0) {
      src_lo_[R] = slo, src_hi_[R] = shi;
      sources = sources || slo <= shi;
      return;
    }
    // The smallest non-zero |ξ| (vectorised): below τ_hi, the row may hold far or edge cells. A
    // cell at exactly 0 is far (with or without a value) or behaves as one (a stale zone: its
    // ℓ is −∞ either way) until its kernels' value leaves 0, which this scan sees.
    T mn = std::numeric_limits<T>::max(), mx = T(0);
#pragma omp simd reduction(min : mn) reduction(max : mx)
    for (int x = 0; x < nx; ++x) {
      const T a = std::abs(xv[x]);
      mn = std::min(mn, a > T(0) ? a : std::numeric_limits<T>::max());
      mx = std::max(mx, s * xv[x]);
    }
    // A quiet row — no activity in the model's direction, no value below τ_hi, now and at its
    // last pass, no far change, no input changed: no zone can have changed (a cell leaves 0
    // only towards an active neighbour's sign, which it then has itself; one reaches 0 only
    // through values below τ_hi). Finite h, models whose activity cannot turn against the
    // input's sign without an input (no inhibitory spread): the rows the wave has not reached
    // cost this scan only.
    const bool quiet = mx <= T(0) && !(mn < hi);
    if (quiet_rows_ && !far_steady_ && quiet && far_quiet_prev_[R] && !far_touch_[R] && slo > shi) {
      far_quiet_[R] = 1;
      src_lo_[R] = slo, src_hi_[R] = shi;
      return;
    }
    far_quiet_[R] = quiet ? 1 : 0;
    far_touch_[R] = 0;
    const int llo = mn < hi ? 0 : INT_MAX, lhi = mn < hi ? nx - 1 : INT_MIN;
    const int clo = std::min(llo, zone_lo_[R]), chi = std::max(lhi, zone_hi_[R]);
    int zlo = INT_MAX, zhi = INT_MIN;
    const std::int8_t* in = sign_.data() + rs;
    const int xa = std::max(clo, 0), xb = std::min(chi, nx - 1);
    {  // Vectorised first: the zones' ranges and whether any cell changes zone. The cell-by-cell
       // pass below (which sets a changed cell's ℓ) runs only then: in a row the wave has not
       // reached (every cell far at 0) never — it was most of a 3-D step's time there.
      const std::uint8_t* zr = zone_.data() + rs;
      int flo = INT_MAX, fhi = INT_MIN, elo = INT_MAX, ehi = INT_MIN, edges = 0, moved = 0;
#pragma omp simd reduction(min : flo, elo) reduction(max : fhi, ehi) reduction(+ : edges, moved)
      for (int x = xa; x <= xb; ++x) {
        const T v = s * xv[x];
        const int neg = (v < T(0)) | ((in[x] != 0) & (v < lo));
        const int below = v < lo, edge = (1 - neg) & (1 - below) & (v < hi), far = (1 - neg) & below;
        const int zn = neg ? kZoneNeg : far ? kZoneFar : edge ? kZoneEdge : kZoneNear;
        flo = std::min(flo, (far | edge) ? x : INT_MAX), fhi = std::max(fhi, (far | edge) ? x : INT_MIN);
        elo = std::min(elo, edge ? x : INT_MAX), ehi = std::max(ehi, edge ? x : INT_MIN);
        edges += edge;
        moved += zn != zr[x];
      }
      if (moved == 0) {
        if (edges > 0) slo = std::min(slo, elo + pad0), shi = std::max(shi, ehi + pad0);
        edge_cells += static_cast<std::size_t>(edges);
        zone_lo_[R] = flo, zone_hi_[R] = fhi;
        src_lo_[R] = slo, src_hi_[R] = shi;
        sources = sources || slo <= shi;
        return;
      }
    }
    for (int x = xa; x <= xb; ++x) {
      const std::size_t p = static_cast<std::size_t>(rs + x);
      const T v = s * xv[x];
      const std::uint8_t zn = (v < T(0) || (in[x] != 0 && v < lo)) ? kZoneNeg : v < lo ? kZoneFar : v < hi ? kZoneEdge : kZoneNear;
      // Rows are classified again while they hold a far or an edge cell (a far cell at 0 may
      // jump above τ_hi in one step, out of the scan's sight).
      if (zn == kZoneEdge || zn == kZoneFar) zlo = std::min(zlo, x), zhi = std::max(zhi, x);
      if (zn == kZoneEdge) slo = std::min(slo, x + pad0), shi = std::max(shi, x + pad0), ++edge_cells;
      if (zn == zone_[p]) continue;
      ly_[p] = zn == kZoneFar && v > T(0) ? std::log(static_cast<double>(v)) : -kInf;
      zone_[p] = zn;
      slo = std::min(slo, x + pad0), shi = std::max(shi, x + pad0);
    }
    zone_lo_[R] = zlo, zone_hi_[R] = zhi;
    src_lo_[R] = slo, src_hi_[R] = shi;
    sources = sources || slo <= shi;

  };
  const int rows = ny * nz;
  std::size_t edges = 0;
  bool sources = false;
  if (active_threads_ <= 1) {
    for (int r = 0; r < rows; ++r) zone_row(r % ny, r / ny, edges, sources);
  } else {
#pragma omp parallel for num_threads(active_threads_) schedule(static) reduction(+ : edges) reduction(|| : sources)
    for (int r = 0; r < rows; ++r) zone_row(r % ny, r / ny, edges, sources);
  }
  far_edge_cells_ = edges;
  far_sources_ = sources;
}

template <class T>
typename NetworkCore<T>::Rank NetworkCore<T>::rank(std::int64_t p, T w) const {
  const auto i = static_cast<std::size_t>(p);
  const T v = far_sign_ * xi_[i] * w;
  // A far cell by its log — unless the kernels hold it again (a far cell at 0 that jumped above
  // τ_lo in one step and was not yet classified).
  if (far_ && zone_[i] == kZoneFar && ly_[i] > -kInf && std::abs(xi_[i]) < far_lo_)
    return {ly_[i] + std::log(static_cast<double>(w)), v, false};
  return {v > T(0) ? std::log(static_cast<double>(v)) : -kInf, v, true};
}

template <class T>
double NetworkCore<T>::log_activity(const Cell& c) const {
  return rank(pix_.index(c), T(1)).l;
}

template void NetworkCore<float>::init_far();
template void NetworkCore<float>::far_forget_all();
template void NetworkCore<float>::far_forget(std::int64_t);
template void NetworkCore<float>::far_touch(std::int64_t);
template void NetworkCore<float>::far_touch_all();
template float NetworkCore<float>::far_signal(std::int64_t) const;
template double NetworkCore<float>::far_level(std::int64_t) const;
template bool NetworkCore<float>::far_legal(std::int64_t, std::size_t, std::size_t) const;
template std::size_t NetworkCore<float>::far_update(bool, double, double, bool, bool);
template void NetworkCore<float>::far_zones();
template NetworkCore<float>::Rank NetworkCore<float>::rank(std::int64_t, float) const;
template double NetworkCore<float>::log_activity(const Cell&) const;
template void NetworkCore<double>::init_far();
template void NetworkCore<double>::far_forget_all();
template void NetworkCore<double>::far_forget(std::int64_t);
template void NetworkCore<double>::far_touch(std::int64_t);
template void NetworkCore<double>::far_touch_all();
template double NetworkCore<double>::far_signal(std::int64_t) const;
template double NetworkCore<double>::far_level(std::int64_t) const;
template bool NetworkCore<double>::far_legal(std::int64_t, std::size_t, std::size_t) const;
template std::size_t NetworkCore<double>::far_update(bool, double, double, bool, bool);
template void NetworkCore<double>::far_zones();
template NetworkCore<double>::Rank NetworkCore<double>::rank(std::int64_t, double) const;
template double NetworkCore<double>::log_activity(const Cell&) const;

}  // namespace binn::lattice

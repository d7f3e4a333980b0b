#include "binn/lattice/network.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "binn/lattice/error.hpp"

namespace binn::lattice {

template <class T>
Network<T>::Network(const Shape& shape, const ShuntingParams& params, const NeighbourhoodSpec& spec)
    : shape_(shape), params_(params), nb_(shape, spec) {
  params_.validate_gain(nb_.inverse_distance_sum(), nb_.size());
  pix_ = Indexer(shape_, nb_.reach());
  dix_ = Indexer(shape_);
  for (const auto& o : nb_.offsets()) {
    off_.push_back(pix_.offset(o.delta));
    w_.push_back(static_cast<T>(params_.mu / o.distance));  // eq. (2.6): w = μ/d
  }
  const std::size_t n = pix_.total();
  xi_.assign(n, T(0));
  pos_.assign(n, T(0));
  pos_next_.assign(n, T(0));
  input_.assign(n, T(0));
  target_.assign(n, 0);
  blocked_.assign(n, 1);  // ghosts of non-periodic axes count as blocked
  for (std::size_t i = 0; i < dix_.total(); ++i) blocked_[padded(i)] = 0;
  refresh_ghosts(pos_);
  row_irr_.assign(static_cast<std::size_t>(shape_.size(1)) * shape_.size(2) + 1, 0);
}

template <class T>
std::int64_t Network<T>::padded(std::size_t dense) const {
  return pix_.index(dix_.cell(static_cast<std::int64_t>(dense)));
}

template <class T>
void Network<T>::set_threads(int n) {
  if (n < 1 || n > 1024) throw ParameterError("threads = " + std::to_string(n) + ": must be in [1, 1024]");
  threads_ = n;
}

template <class T>
void Network<T>::set_obstacles(std::span<const std::uint8_t> blocked) {
  if (blocked.size() != dix_.total())
    throw ParameterError("obstacles: " + std::to_string(blocked.size()) + " cells given, lattice has " +
                         std::to_string(dix_.total()));
  for (std::size_t i = 0; i < blocked.size(); ++i) {
    const auto p = padded(i);
    blocked_[p] = blocked[i] ? 1 : 0;
    input_[p] = target_[p] ? T(params_.E) : (blocked_[p] ? T(-params_.E) : T(0));  // eq. (2.4)
  }
  irregular_dirty_ = true;
}

template <class T>
void Network<T>::set_obstacle(const Cell& c, bool b) {
  if (!shape_.contains(c)) throw ParameterError("obstacle cell outside the lattice");
  const auto p = pix_.index(c);
  if ((blocked_[p] != 0) == b) return;
  blocked_[p] = b ? 1 : 0;
  input_[p] = target_[p] ? T(params_.E) : (b ? T(-params_.E) : T(0));  // eq. (2.4)
  irregular_dirty_ = true;
}

template <class T>
void Network<T>::set_target(const Cell& c, bool t) {
  if (!shape_.contains(c)) throw ParameterError("target cell outside the lattice");
  const auto p = pix_.index(c);
  target_[p] = t ? 1 : 0;
  input_[p] = t ? T(params_.E) : (blocked_[p] ? T(-params_.E) : T(0));  // eq. (2.4)
}

template <class T>
void Network<T>::clear_targets() {
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    const auto p = padded(i);
    if (target_[p]) set_target(dix_.cell(static_cast<std::int64_t>(i)), false);
  }
}

template <class T>
void Network<T>::refresh_ghosts(std::vector<T>& buf) const {
  for (int a = 0; a < shape_.axes(); ++a) {
    if (!shape_.axis(a).periodic || pix_.pad(a) == 0) continue;
    const int p = pix_.pad(a), n = shape_.size(a);
    const int b1 = (a + 1) % kMaxAxes, b2 = (a + 2) % kMaxAxes;
    for (int q2 = 0; q2 < pix_.extent(b2); ++q2)
      for (int q1 = 0; q1 < pix_.extent(b1); ++q1) {
        const std::int64_t line = q1 * pix_.stride(b1) + q2 * pix_.stride(b2);
        for (int g = 0; g < p; ++g) {
          buf[line + g * pix_.stride(a)] = buf[line + (g + n) * pix_.stride(a)];
          buf[line + (p + n + g) * pix_.stride(a)] = buf[line + (p + g) * pix_.stride(a)];
        }
      }
  }
}

template <class T>
bool Network<T>::connection_legal(std::int64_t pi, std::size_t k) const {
  const Cell c = pix_.cell(pi);
  const auto& o = nb_.offsets()[k];
  if (!shape_.contains(shifted(shape_, c, o.delta))) return true;  // a zero ghost: adds nothing
  return between_clear(shape_, c, o, nb_.spec().corner_cutting,
                       [&](const Cell& m) { return blocked_[pix_.index(m)] != 0; });
}

template <class T>
void Network<T>::rebuild_irregular() {
  irr_cell_.clear();
  irr_begin_.assign(1, 0);
  irr_k_.clear();
  const int n0 = shape_.size(0), n1 = shape_.size(1), n2 = shape_.size(2);
  std::vector<std::uint16_t> legal;
  for (int z = 0; z < n2; ++z)
    for (int y = 0; y < n1; ++y) {
      row_irr_[static_cast<std::size_t>(z) * n1 + y] = static_cast<std::uint32_t>(irr_cell_.size());
      for (int x = 0; x < n0; ++x) {
        const auto pi = pix_.index({x, y, z});
        legal.clear();
        for (std::size_t k = 0; k < nb_.size(); ++k)
          if (connection_legal(pi, k)) legal.push_back(static_cast<std::uint16_t>(k));
        if (legal.size() == nb_.size()) continue;
        irr_cell_.push_back(pi);
        irr_k_.insert(irr_k_.end(), legal.begin(), legal.end());
        irr_begin_.push_back(static_cast<std::uint32_t>(irr_k_.size()));
      }
    }
  row_irr_.back() = static_cast<std::uint32_t>(irr_cell_.size());
  irregular_dirty_ = false;
}

namespace {

// One row of eq. (2.7) with the linearly-implicit update. Steady: h = ∞.
template <class T, bool Steady, bool Count>
std::size_t update_row(int n0, const T* __restrict acc, const T* __restrict in, T* __restrict xi,
                       T* __restrict pos, T A, T B, T D, T h, T tol) {
  std::size_t changed = 0;
#pragma omp simd reduction(+ : changed)
  for (int x = 0; x < n0; ++x) {
    const T I = in[x];
    const T sp = std::max(I, T(0)) + acc[x];  // [I]^+ + Σ w [ξ_j]^+
    const T sm = std::max(-I, T(0));          // [I]^-
    T v;
    if constexpr (Steady) {
      v = (B * sp - D * sm) / (A + sp + sm);  // equilibrium of eq. (2.7) for frozen inputs
    } else {
      // ξ' = (ξ + h(B S+ − D S−)) / (1 + h(A + S+ + S−)): backward Euler in ξ_i, eq. (2.7)
      v = (xi[x] + h * (B * sp - D * sm)) / (T(1) + h * (A + sp + sm));
    }
    if constexpr (Count) changed += std::abs(v - xi[x]) > tol * std::abs(v) ? 1u : 0u;
    xi[x] = v;
    pos[x] = std::max(v, T(0));
  }
  return changed;
}

}  // namespace

template <class T>
std::size_t Network<T>::step(double h, double rel_tol) {
  if (!(h > 0.0)) throw ParameterError("step h = " + std::to_string(h) + ": must be > 0");
  if (irregular_dirty_) rebuild_irregular();
  const int n0 = shape_.size(0), n1 = shape_.size(1);
  const std::int64_t rows = static_cast<std::int64_t>(n1) * shape_.size(2);
  const T A = T(params_.A), B = T(params_.B), D = T(params_.D);
  const bool steady = std::isinf(h);
  const T hh = steady ? T(0) : T(h);
  const T tol = T(std::max(rel_tol, 0.0));
  const bool count = rel_tol >= 0.0;
  const std::size_t K = off_.size();
  std::size_t changed = 0;
#pragma omp parallel num_threads(threads_) reduction(+ : changed)
  {
    std::vector<T> acc(static_cast<std::size_t>(n0));
#pragma omp for schedule(static)
    for (std::int64_t r = 0; r < rows; ++r) {
      const int y = static_cast<int>(r % n1), z = static_cast<int>(r / n1);
      const std::int64_t base = pix_.index({0, y, z});
      T* __restrict a = acc.data();
      std::fill(a, a + n0, T(0));
      for (std::size_t k = 0; k < K; ++k) {  // lateral sum Σ_j w_ij [ξ_j]^+ of eq. (2.7)
        const T w = w_[k];
        const T* __restrict src = pos_.data() + base + off_[k];
#pragma omp simd
        for (int x = 0; x < n0; ++x) a[x] += w * src[x];
      }
      for (auto e = row_irr_[r]; e < row_irr_[r + 1]; ++e) {  // cells with illegal diagonals
        const std::int64_t c = irr_cell_[e];
        T s = 0;
        for (auto q = irr_begin_[e]; q < irr_begin_[e + 1]; ++q) s += w_[irr_k_[q]] * pos_[c + off_[irr_k_[q]]];
        a[c - base] = s;
      }
      const T* in = input_.data() + base;
      T* xi = xi_.data() + base;
      T* pn = pos_next_.data() + base;
      if (steady)
        changed += count ? update_row<T, true, true>(n0, a, in, xi, pn, A, B, D, hh, tol)
                         : update_row<T, true, false>(n0, a, in, xi, pn, A, B, D, hh, tol);
      else
        changed += count ? update_row<T, false, true>(n0, a, in, xi, pn, A, B, D, hh, tol)
                         : update_row<T, false, false>(n0, a, in, xi, pn, A, B, D, hh, tol);
    }
  }
  refresh_ghosts(pos_next_);
  pos_.swap(pos_next_);
  return changed;
}

template <class T>
void Network<T>::derivative(std::span<const double> xi, std::span<double> dxi) const {
  BINN_ASSERT(xi.size() == dix_.total() && dxi.size() == dix_.total());
  const double A = params_.A, B = params_.B, D = params_.D;
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    const Cell c = dix_.cell(static_cast<std::int64_t>(i));
    const auto pi = pix_.index(c);
    const double I = static_cast<double>(input_[pi]);
    double lateral = 0.0;
    for (std::size_t k = 0; k < nb_.size(); ++k) {
      const Cell j = shifted(shape_, c, nb_.offsets()[k].delta);
      if (!shape_.contains(j) || !connection_legal(pi, k)) continue;
      lateral += params_.mu / nb_.offsets()[k].distance * std::max(xi[dix_.index(j)], 0.0);
    }
    const double x = xi[i];
    // eq. (2.7)
    dxi[i] = -A * x + (B - x) * (std::max(I, 0.0) + lateral) - (D + x) * std::max(-I, 0.0);
  }
}

template <class T>
std::vector<double> Network<T>::activity() const {
  std::vector<double> out(dix_.total());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<double>(xi_[padded(i)]);
  return out;
}

template <class T>
void Network<T>::set_activity(std::span<const double> xi) {
  if (xi.size() != dix_.total()) throw ParameterError("activity: wrong number of cells");
  for (std::size_t i = 0; i < xi.size(); ++i) {
    const T v = T(std::clamp(xi[i], -params_.D, params_.B));
    xi_[padded(i)] = v;
    pos_[padded(i)] = std::max(v, T(0));
  }
  refresh_ghosts(pos_);
}

template <class T>
void Network<T>::reset() {
  std::fill(xi_.begin(), xi_.end(), T(0));
  std::fill(pos_.begin(), pos_.end(), T(0));
}

template <class T>
bool Network<T>::legal_move(const Cell& c, std::size_t k) const {
  const auto& o = nb_.offsets()[k];
  const Cell j = shifted(shape_, c, o.delta);
  if (!shape_.contains(j) || blocked_[pix_.index(j)]) return false;
  return between_clear(shape_, c, o, nb_.spec().corner_cutting,
                       [&](const Cell& m) { return blocked_[pix_.index(m)] != 0; });
}

template <class T>
Move Network<T>::next_move(const Cell& c) const {
  Move best{c, -1};
  T best_v = T(0);
  for (std::size_t k = 0; k < nb_.size(); ++k) {
    if (!legal_move(c, k)) continue;
    const Cell j = shifted(shape_, c, nb_.offsets()[k].delta);
    const T v = xi_[pix_.index(j)];
    if (best.offset < 0 || v > best_v) {  // strict: ties keep the earlier offset
      best = {j, static_cast<int>(k)};
      best_v = v;
    }
  }
  if (best.offset < 0 || !(best_v > xi_[pix_.index(c)])) return {c, -1};  // eq. (2.8), stay
  return best;
}

template class Network<float>;
template class Network<double>;

}  // namespace binn::lattice

// The lattice step kernels, compiled once per instruction-set level (docs/portability.md):
// network_kernels_x86_64.cpp, _v3.cpp and _v4.cpp each define BINN_KERNEL_NS and include
// this file with their -march. Everything here is either in the level's namespace or a
// Network member template of the level's Tag, so no two levels share a symbol (a shared
// one would let the linker pick a wider level's copy for every caller). No allocation and
// no out-of-line library call happens here: prepare_scratch() sizes the buffers first.
#include <omp.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#if (defined(__AVX512F__) && defined(__AVX512VL__)) || defined(__BMI2__)
#include <immintrin.h>
#endif
#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define BINN_HW_FLUSH 1
#else
#define BINN_HW_FLUSH 0
#endif

#include "binn/lattice/network.hpp"
#include "network_core.hpp"
#include "kernels.hpp"

#ifndef BINN_KERNEL_NS
#error "define BINN_KERNEL_NS (kernel_x86_64, kernel_v3 or kernel_v4) before including network_kernels.inc"
#endif

namespace binn::lattice {

namespace BINN_KERNEL_NS {
namespace {

// The models' coefficients: dξ_i/dt = −a ξ_i + b for frozen neighbour signals, where
// Ep = Σ w [ξ_j]^+ (max-lateral: max_j w [ξ_j]^+) and Nn = Σ w [ξ_j − σ]^− (σ = 0 for the
// inhibitory variants, whose input is J = −I).
template <class T>
struct Coef {
  T A, B, D, beta, gamma;
};

template <Model M, class T>
inline void coefficients(T I, T Ep, T Nn, const Coef<T>& k, T& a, T& b) {
  const T ip = std::max(I, T(0)), im = std::max(-I, T(0));  // [I]^+, [I]^−
  if constexpr (M == Model::Shunting) {  // eq. (2.7)
    const T sp = ip + Ep, sm = im;
    a = k.A + sp + sm;
    b = k.B * sp - k.D * sm;
  } else if constexpr (M == Model::ShuntingInhibitory) {  // eq. (2.17): [J]^+ = [I]^−, [J]^− = [I]^+
    const T sp = im, sm = ip + Nn;
    a = k.A + sp + sm;
    b = k.B * sp - k.D * sm;
  } else if constexpr (M == Model::Additive) {  // eq. (2.23)
    a = k.A;
    b = I + Ep;
  } else if constexpr (M == Model::AdditiveInhibitory) {  // eq. (2.28), J = −I, lateral −Σ w [ξ_j]^−
    a = k.A;
    b = -I - Nn;
  } else if constexpr (M == Model::Safety) {  // eq. (3.4), v = β w (3.3)
    const T sp = ip + Ep, sm = im + k.beta * Nn;
    a = k.A + sp + sm;
    b = k.B * sp - k.D * sm;
  } else if constexpr (M == Model::SafetyAdditive) {  // eq. (3.11)
    a = k.A;
    b = I + Ep - k.beta * Nn;
  } else if constexpr (M == Model::Glasius) {  // eq. (2.33): dz/dt = −z + g(I + Σ w z_j), g of (2.35)
    const T u = I + Ep;
    a = T(1);
    b = u < T(0) ? T(0) : (u <= T(1) ? k.gamma * u : T(1));
  } else if constexpr (M == Model::GlasiusContinuous) {  // (2.33), g continuous: γa on [0, 1/γ] (docs/models.md)
    const T u = I + Ep;
    a = T(1);
    b = u < T(0) ? T(0) : (k.gamma * u <= T(1) ? k.gamma * u : T(1));
  } else if constexpr (M == Model::ShuntingMargin) {  // binn's: (2.7) with inhibition Nn·Ep, Nn = κ_i (docs/models.md)
    const T sp = ip + Ep, sm = im + Nn * Ep;
    a = k.A + sp + sm;
    b = k.B * sp - k.D * sm;
  } else {  // max-lateral: shunting external input, additive lateral max (docs/models.md)
    a = k.A + ip + im;
    b = k.B * ip - k.D * im + k.A * Ep;
  }
}

// Subnormals are flushed to zero: they are ~100x slower to compute with and carry no usable
// gradient (docs/numerics.md); reach ends at the smallest normal. On x86 the kernels run
// with the FPU's flush-to-zero and denormals-are-zero modes set for the step (per thread,
// restored after), which flushes every subnormal result in hardware; elsewhere the update
// flushes its result explicitly. The explicit compare cost float a third of its throughput.
class FlushSubnormals {
 public:
#if BINN_HW_FLUSH
  FlushSubnormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }  // FTZ | DAZ
  ~FlushSubnormals() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
};

// The linearly-implicit (backward-Euler in ξ_i) update of dξ/dt = −aξ + b: a convex
// combination of ξ_i and its equilibrium b/a, stable for every h > 0. Steady: h = ∞.
template <class T>
inline T flushed(T v) {
  if constexpr (BINN_HW_FLUSH) return v;  // flushed by the FPU mode (FlushSubnormals)
  return std::abs(v) < std::numeric_limits<T>::min() ? T(0) : v;
}

template <class T, bool Steady>
inline T advance(T a, T b, T xi, T h) {
  return flushed(Steady ? b / a : (xi + h * b) / (T(1) + h * a));
}

// One neuron of eq. (2.7), the default model (the fast box kernel's update).
template <class T, bool Steady>
inline T neuron(T I, T lateral, T xi, T A, T B, T D, T h) {
  T a, b;
  coefficients<Model::Shunting>(I, lateral, T(0), Coef<T>{A, B, D, T(0), T(0)}, a, b);
  return advance<T, Steady>(a, b, xi, h);
}

template <class T>
inline bool changed_by(T v, T old, T tol) { return std::abs(v - old) > tol * std::abs(v); }

// A run of n neurons: lateral(i) gives Σ w [ξ_j]^+ for the i-th.
template <class T, bool Steady, bool Count, bool WritePos, class Lateral>
std::size_t update_run(std::int64_t n, Lateral&& lateral, const std::int8_t* __restrict in, T E, T* __restrict xi,
                       T* __restrict pos, T A, T B, T D, T h, T tol) {
  // Finite steps: eq. (2.7)'s linearly-implicit step with I = E·s (s ∈ {−1, 0, 1}, eq. 2.4)
  // folded into constants: with L = Σ w [ξ_j]^+, [I]^+ = E·(|s| + s)/2, [I]^− = E·(|s| − s)/2,
  //   ξ' = (ξ + h·B·L + h·(B[I]^+ − D[I]^−)) / (1 + h·A + h·L + h·E·|s|),
  // the quotient of advance(a, b) with a = A + [I]^+ + L + [I]^−, b = B([I]^+ + L) − D[I]^−
  // (rounded differently), in about a third fewer vector operations: the update is bound by
  // them on CPUs with little floating-point throughput (docs/performance.md).
  const T hB = h * B, hE = h * E, d0 = T(1) + h * A;
  const T k1 = hE * (B + D) / T(2), k2 = hE * (B - D) / T(2);
  std::size_t changed = 0;
#pragma omp simd reduction(+ : changed)
  for (std::int64_t i = 0; i < n; ++i) {
    const T L = lateral(i);
    T v;
    if constexpr (Steady) {
      v = neuron<T, Steady>(E * T(in[i]), L, xi[i], A, B, D, h);
    } else {
      const T s = T(in[i]), as = std::abs(s);
      v = flushed((xi[i] + hB * L + (s * k1 + as * k2)) / (d0 + h * L + as * hE));
    }
    if constexpr (Count) changed += changed_by(v, xi[i], tol) ? 1u : 0u;
    xi[i] = v;
    if constexpr (WritePos) pos[i] = std::max(v, T(0));
  }
  return changed;
}

}  // namespace
}  // namespace BINN_KERNEL_NS
using namespace BINN_KERNEL_NS;

template <class T>
template <class Level, class Lateral>
std::size_t NetworkCore<T>::update(bool steady, bool count, std::int64_t base, std::int64_t n, Lateral&& lat, T h,
                               T tol) {
  const T A = T(params_.A), B = T(params_.B), D = T(params_.D), E = T(params_.E);
  const std::int8_t* in = sign_.data() + base;
  T* xi = xi_.data() + base;
  if (inplace_) {  // 3-D box kernel: ξ only, [ξ]^+ taken where it is read
    if (steady)
      return count ? update_run<T, true, true, false>(n, lat, in, E, xi, nullptr, A, B, D, h, tol)
                   : update_run<T, true, false, false>(n, lat, in, E, xi, nullptr, A, B, D, h, tol);
    return count ? update_run<T, false, true, false>(n, lat, in, E, xi, nullptr, A, B, D, h, tol)
                 : update_run<T, false, false, false>(n, lat, in, E, xi, nullptr, A, B, D, h, tol);
  }
  T* pn = pos_next_.data() + base;
  if (steady)
    return count ? update_run<T, true, true, true>(n, lat, in, E, xi, pn, A, B, D, h, tol)
                 : update_run<T, true, false, true>(n, lat, in, E, xi, pn, A, B, D, h, tol);
  return count ? update_run<T, false, true, true>(n, lat, in, E, xi, pn, A, B, D, h, tol)
               : update_run<T, false, false, true>(n, lat, in, E, xi, pn, A, B, D, h, tol);
}

template <class T>
template <class Level>
T NetworkCore<T>::masked_lateral(std::uint32_t e) const {
  const std::int64_t c = irr_cell_[e];
  T s = 0;
  for (auto q = irr_begin_[e]; q < irr_begin_[e + 1]; ++q) s += w_[irr_k_[q]] * pos_[c + off_[irr_k_[q]]];
  return s;
}

namespace BINN_KERNEL_NS {
namespace {

// masked_lateral() from ξ: Σ w [ξ_j]^+ over the legal connections of irregular cell e. (Not
// the full stencil minus the masked share: across a wall corner that difference cancels
// catastrophically where the legal neighbours are many orders below the masked one.)
// Four lanes of T (GCC/Clang vector extensions: AVX with -march=native, SSE pairs without).
template <class U>
struct Vec4;
template <>
struct Vec4<float> {
  typedef float type __attribute__((vector_size(16)));
};
template <>
struct Vec4<double> {
  typedef double type __attribute__((vector_size(32)));
};


// 3-D box kernel, the masked cell at c (legal: its legal connections' bits in box order;
// w = box_w_): nine rows (dz, dy) of four ξ each (dx = −1, 0, 1 and a slack lane of weight 0),
// [ξ]^+ taken, times the row's weights for its three mask bits.
template <class T>
[[gnu::always_inline]] inline T masked_box_sum(const T* c, std::int64_t s1, std::int64_t s2, std::uint32_t legal,
                                               const T* w) {
  using V4 = typename Vec4<T>::type;
  // Row (dz, dy) starts at b[dz + 1] + (dy + 1)·s1: three bases and two strides, no per-row offset.
  const T* b0 = c - 1 - s1 - s2;
  const T* const b[3] = {b0, b0 + s2, b0 + 2 * s2};
#if defined(__AVX512F__) && defined(__AVX512VL__)
  if constexpr (std::is_same_v<T, double>) {
    // AVX-512VL: a row's legal bits are the lane mask of a multiply-add with the row's full weights (no
    // weight row to pick). The mask's 4th lane takes the next row's first bit, but that lane's
    // weight is 0 (the slack lane), as it is below: the same sum, lane by lane.
    const __m256d zero = _mm256_setzero_pd();
    __m256d acc = zero;
    for (int r = 0; r < 9; ++r) {
      const __m256d x = _mm256_max_pd(_mm256_loadu_pd(b[r / 3] + (r % 3) * s1), zero);
      const __m256d wr = _mm256_loadu_pd(w + (r * 8 + 7) * 4);
      acc = _mm256_mask_add_pd(acc, static_cast<__mmask8>(legal >> (3 * r)), acc, _mm256_mul_pd(wr, x));  // no FMA: as the other levels round
    }
    const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(acc), _mm256_extractf128_pd(acc, 1));  // (a0 + a2, a1 + a3)
    return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
  }
#endif
  const V4 zero = {T(0), T(0), T(0), T(0)};
  V4 acc = zero;
  for (int r = 0; r < 9; ++r) {
    V4 x, wr;
    std::memcpy(&x, b[r / 3] + (r % 3) * s1, sizeof(V4));
    std::memcpy(&wr, w + (r * 8 + ((legal >> (3 * r)) & 7u)) * 4, sizeof(V4));
    acc += wr * (x > zero ? x : zero);
  }
  return (acc[0] + acc[2]) + (acc[1] + acc[3]);
}

}  // namespace
}  // namespace BINN_KERNEL_NS

template <class T>
template <class Level>
T NetworkCore<T>::masked_max(std::uint32_t e) const {
  const std::int64_t c = irr_cell_[e];
  T s = 0;
  for (auto q = irr_begin_[e]; q < irr_begin_[e + 1]; ++q) s = std::max(s, w_[irr_k_[q]] * pos_[c + off_[irr_k_[q]]]);
  return s;
}

template <class T>
template <class Level>
T NetworkCore<T>::masked_neg(std::uint32_t e) const {
  const std::int64_t c = irr_cell_[e];
  T s = 0;
  for (auto q = irr_begin_[e]; q < irr_begin_[e + 1]; ++q) s += w_[irr_k_[q]] * neg_[c + off_[irr_k_[q]]];
  return s;
}

namespace BINN_KERNEL_NS {
namespace {

template <Model M, bool Steady, bool Count, class T>
std::size_t update_row_model(int n0, const T* __restrict in, const T* __restrict ep, const T* __restrict nn,
                             T* __restrict xi, T* __restrict pos, T* __restrict neg, const Coef<T>& k, T sigma,
                             T h, T tol) {
  std::size_t changed = 0;
  for (int x = 0; x < n0; ++x) {
    T a, b;
    coefficients<M>(in[x], ep ? ep[x] : T(0), nn ? nn[x] : T(0), k, a, b);
    const T v = advance<T, Steady>(a, b, xi[x], h);
    if constexpr (Count) changed += changed_by(v, xi[x], tol) ? 1u : 0u;
    xi[x] = v;
    pos[x] = std::max(v, T(0));
    if (neg) neg[x] = std::max(sigma - v, T(0));  // [ξ − σ]^−
  }
  return changed;
}

template <Model M, class T>
std::size_t update_row_dispatch(bool steady, bool count, int n0, const T* in, const T* ep, const T* nn, T* xi,
                                T* pos, T* neg, const Coef<T>& k, T sigma, T h, T tol) {
  if (steady)
    return count ? update_row_model<M, true, true>(n0, in, ep, nn, xi, pos, neg, k, sigma, h, tol)
                 : update_row_model<M, true, false>(n0, in, ep, nn, xi, pos, neg, k, sigma, h, tol);
  return count ? update_row_model<M, false, true>(n0, in, ep, nn, xi, pos, neg, k, sigma, h, tol)
               : update_row_model<M, false, false>(n0, in, ep, nn, xi, pos, neg, k, sigma, h, tol);
}

}  // namespace
}  // namespace BINN_KERNEL_NS

// Every model but the default on any neighbourhood: the lateral signals of a row into row
// buffers (sum, or max for max-lateral), masked cells patched, then the model's update.
template <class T>
template <class Level>
std::size_t NetworkCore<T>::step_models(bool steady, bool count, T h, T tol) {
  const int n0 = shape_.size(0), n1 = shape_.size(1);
  const std::int64_t rows = static_cast<std::int64_t>(n1) * shape_.size(2);
  const std::size_t K = nb_.size();
  const Model model = params_.model;
  const bool use_max = model == Model::MaxLateral;
  const Coef<T> k{T(params_.A), T(params_.B), T(params_.D), T(params_.beta), T(params_.gamma)};
  const T sigma = neg_threshold_;
  std::size_t changed = 0;
#pragma omp parallel num_threads(active_threads_) reduction(+ : changed)
  {
    const FlushSubnormals flush;
    // Row buffers of this thread, sized by prepare_scratch() (no allocation in a kernel: its
    // out-of-line library code would carry this level's instructions, docs/portability.md).
    Scratch& sc = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::int64_t r = 0; r < rows; ++r) {
      const int y = static_cast<int>(r % n1), z = static_cast<int>(r / n1);
      const std::int64_t base = pix_.index({0, y, z});
      const std::size_t pb = plane_base(z);
      T* ep = has_pos_ ? sc.acc.data() : nullptr;
      T* nn = has_neg_ ? sc.l.data() : nullptr;
      // Σ_k w_k S[i + off_k] (or the max, for max-lateral) of a signal S over the row.
      auto lateral = [&](T* acc, const std::vector<T>& signal, auto max) {
        for (int x = 0; x < n0; ++x) acc[x] = T(0);
        for (std::size_t q = 0; q < K; ++q) {
          const T w = w_[pb + q];
          const T* __restrict src = signal.data() + base + off_[pb + q];
          T* __restrict a = acc;
          if constexpr (decltype(max)::value) {
#pragma omp simd
            for (int x = 0; x < n0; ++x) a[x] = std::max(a[x], w * src[x]);
          } else {
#pragma omp simd
            for (int x = 0; x < n0; ++x) a[x] += w * src[x];
          }
        }
      };
      if (ep && use_max) lateral(ep, pos_, std::true_type{});
      if (ep && !use_max) lateral(ep, pos_, std::false_type{});
      if (nn) lateral(nn, neg_, std::false_type{});
      for (auto e = row_irr_[r]; e < row_irr_[r + 1]; ++e) {
        const std::int64_t x = irr_cell_[e] - base;
        if (ep) ep[x] = use_max ? masked_max<Level>(e) : masked_lateral<Level>(e);
        if (nn) nn[x] = masked_neg<Level>(e);
      }
      const T* in = input_.data() + base;
      T* xi = xi_.data() + base;
      T* pn = pos_next_.data() + base;
      T* ng = has_neg_ ? neg_next_.data() + base : nullptr;
      std::size_t c = 0;
      switch (model) {
        case Model::Shunting:
        case Model::ShuntingClearance: c = update_row_dispatch<Model::Shunting>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::ShuntingInhibitory: c = update_row_dispatch<Model::ShuntingInhibitory>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::Additive: c = update_row_dispatch<Model::Additive>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::AdditiveInhibitory: c = update_row_dispatch<Model::AdditiveInhibitory>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::Safety: c = update_row_dispatch<Model::Safety>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::SafetyAdditive: c = update_row_dispatch<Model::SafetyAdditive>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::Glasius: c = update_row_dispatch<Model::Glasius>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::GlasiusContinuous: c = update_row_dispatch<Model::GlasiusContinuous>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::MaxLateral: c = update_row_dispatch<Model::MaxLateral>(steady, count, n0, in, ep, nn, xi, pn, ng, k, sigma, h, tol); break;
        case Model::ShuntingMargin:  // κ_i in the inhibitory slot
          c = update_row_dispatch<Model::ShuntingMargin>(steady, count, n0, in, ep, kap_.data() + base, xi, pn, ng, k, sigma, h, tol);
          break;
      }
      changed += c;
    }
  }
  return changed;
}

// Box neighbourhood (r0 = 2 in cells). The lateral sum of eq. (2.7) splits by θ-plane into
// two 9-point plane stencils of [ξ]^+,
//   S_c(P)(i) = c0 P + c1 (P[x±1]) + c2 (P[y±1]) + c3 (P[x±1, y±1])   (sums over the ±),
//   Σ_j w_ij [ξ_j]^+ = S_(0,wx,wy,wxy)(P_z) + V_(z−1) + V_(z+1),  V_z = S_(wz,wxz,wyz,wxyz)(P_z),
// so each plane's V is computed once and used by both neighbours (three rolling planes per
// thread). Loops run flat over whole padded rows, ghost columns included (no per-row
// remainder): ghost results are reset afterwards, and the cells with masked (corner-cut)
// connections are recomputed exactly from the connection lists.
template <class T>
template <class Level>
std::size_t NetworkCore<T>::step_box(bool steady, bool count, T h, T tol) {
  const int units = shape_.axes() == 3 ? shape_.size(2) : shape_.size(1);
  const int threads = std::max(1, std::min(active_threads_, units));
  // One thread runs the share directly, not in an OpenMP region: the region's outlined body
  // reloads captured values inside the loops (measured: float 1.0 -> 1.4 G neurons/s).
  if (threads == 1) return step_box_share<Level>(steady, count, h, tol, 0, 1);
  std::size_t changed_total = 0;
#pragma omp parallel num_threads(threads) reduction(+ : changed_total)
  changed_total += step_box_share<Level>(steady, count, h, tol, omp_get_thread_num(), omp_get_num_threads());
  return changed_total;
}

// Thread t of nt: θ-planes (3-D) or rows (2-D) [t·units/nt, (t+1)·units/nt).
template <class T>
template <class Level>
std::size_t NetworkCore<T>::step_box_share(bool steady, bool count, T h, T tol, int t, int nt) {
  const int n0 = shape_.size(0), n1 = shape_.size(1), n2 = shape_.size(2);
  const bool has_z = shape_.axes() == 3;
  const std::int64_t s1 = pix_.stride(1), s2 = has_z ? pix_.stride(2) : 0;
  const std::int64_t plane = has_z ? s2 : static_cast<std::int64_t>(pix_.total());
  const bool wrap_x = shape_.axis(0).periodic;
  const int units = has_z ? n2 : n1;  // 3-D: blocks of θ-planes per thread; 2-D: blocks of rows
  const FlushSubnormals flush;
  const int ua = static_cast<int>(static_cast<std::int64_t>(units) * t / nt);
  const int ub = static_cast<int>(static_cast<std::int64_t>(units) * (t + 1) / nt);
  const int za = has_z ? ua : 0, zb = has_z ? ub : 1;
  const int ya = has_z ? 0 : ua, yb = has_z ? n1 : ub;
  // Flat range of a plane's rows [ya, yb): from (x=0, y=ya) to (x=n0−1, y=yb−1), padded.
  const std::int64_t f0 = (ya + 1) * s1 + 1, fn = (yb - ya - 1) * s1 + n0;
  // 3-D: V in three rolling slots and a fourth for the next thread's first plane, the
  // in-plane part L in two; kept between steps (a fresh allocation per step costs page
  // faults that were a third of the step time).
  Scratch& sc = scratch_[static_cast<std::size_t>(t)];  // sized by prepare_scratch()
  std::vector<T>& vbuf = sc.v;
  std::vector<T>& lbuf = sc.l;
  // Rows per chunk: about 4096 neurons, at least one row.
  const int chunk_rows = std::max(1, static_cast<int>(4096 / s1));
  std::vector<T>& acc = sc.acc;
  const T wx = wx_, wy = wy_, wz = wz_, wxy = wxy_, wxz = wxz_, wyz = wyz_, wxyz = wxyz_;
  std::int64_t changed = 0;
  // 3-D: ξ is updated in place and [ξ]^+ = max(ξ, 0) is taken where it is read. Plane z is
  // updated only after every stencil and masked sum that reads it: V and L of plane z + 1
  // are computed before plane z is updated, so each reads old values (a Jacobi step, as
  // with the double-buffered [ξ]^+). Both plane stencils of padded plane zp come from one
  // read of its 3×3 windows: V into `vslot` and, when asked, L into slot zp % 2.
  auto stencils = [&](int zp, bool with_l, int vslot) {
    {  // [ξ]^+ of the plane and its ghost rows, once
      const T* __restrict x = xi_.data() + zp * s2;
      T* __restrict q = sc.p.data();
      const T zero = T(0);
#pragma omp simd
      for (std::int64_t i = f0 - s1 - 1; i < f0 + fn + s1 + 1; ++i) q[i] = std::max(x[i], zero);
    }
    const T* __restrict p = sc.p.data() + f0;
    T* __restrict ov = vbuf.data() + vslot * plane + f0;
    if (!with_l) {
#pragma omp simd
      for (std::int64_t i = 0; i < fn; ++i)
        ov[i] = wz * p[i] + wxz * (p[i - 1] + p[i + 1]) + wyz * (p[i - s1] + p[i + s1]) +
                wxyz * ((p[i - s1 - 1] + p[i - s1 + 1]) + (p[i + s1 - 1] + p[i + s1 + 1]));
      return;
    }
    T* __restrict ol = lbuf.data() + (zp % 2) * plane + f0;
#pragma omp simd
    for (std::int64_t i = 0; i < fn; ++i) {
      const T ax = p[i - 1] + p[i + 1], ay = p[i - s1] + p[i + s1];
      const T axy = (p[i - s1 - 1] + p[i - s1 + 1]) + (p[i + s1 - 1] + p[i + s1 + 1]);
      ov[i] = wz * p[i] + wxz * ax + wyz * ay + wxyz * axy;
      ol[i] = wx * ax + wy * ay + wxy * axy;
    }
  };
  // The masked cells' lateral sums of interior plane z, from old ξ (irr_val_).
  auto masked_plane = [&](int z) {
    const auto e1 = row_irr_[static_cast<std::int64_t>(z + 1) * n1];
    const T* __restrict x = xi_.data();
    const std::int64_t* __restrict cells = irr_cell_.data();
    const std::uint32_t* __restrict legal = irr_legal_.data();
    const T* __restrict w = box_w_.data();
    T* __restrict out = irr_val_.data();
    for (auto e = row_irr_[static_cast<std::int64_t>(z) * n1]; e < e1; ++e)
      out[e] = masked_box_sum(x + cells[e], s1, s2, legal[e], w);
  };
  // Ghost columns between the rows of padded plane zp (flat runs compute them too).
  auto ghost_columns = [&](int zp, auto&& f) {
    for (int y = ya; y + 1 < yb; ++y)
      for (const std::int64_t g : {(y + 1) * s1 + n0 + 1, (y + 2) * s1}) f(zp * s2 + g);
  };
  if (has_z && za < zb) {
    // Before the barrier, what reads the neighbouring threads' planes za − 1 and zb, which
    // they update in place after it: V of both, the masked sums of planes za and zb − 1.
    stencils(za, false, za % 3);
    stencils(zb + 1, false, 3);
    masked_plane(za);
    if (zb - 1 > za) masked_plane(zb - 1);
  }
  if (has_z && nt > 1) {
#pragma omp barrier
  }
  if (za < zb && ya < yb) {
    if (has_z) stencils(za + 1, true, (za + 1) % 3);
    for (int z = za; z < zb; ++z) {
      const int zp = z + (has_z ? 1 : 0);
      if (has_z) {
        if (z + 1 < zb) stencils(zp + 1, true, (zp + 1) % 3);
        if (z + 1 < zb - 1) masked_plane(z + 1);
        ghost_columns(zp, [&](std::int64_t gi) { xi_[gi] = 0; });  // read by now; see below
      }
      const T* __restrict pz = pos_.data() + zp * s2;  // plane starts (2-D)
      const T* __restrict lz = has_z ? lbuf.data() + (zp % 2) * plane : nullptr;
      const T* __restrict vmz = has_z ? vbuf.data() + ((zp + 2) % 3) * plane : nullptr;
      const T* __restrict vpz = has_z ? vbuf.data() + (z + 1 < zb ? (zp + 1) % 3 : 3) * plane : nullptr;
      if (!has_z && track_) {  // settling: row by row, the columns next to the last step's changes
        const T* __restrict p = pz;
        sc.tracked = 0;
        for (int y = ya; y < yb; ++y) {
          int a = 0, b = n0 - 1;
          if (act_valid_) {
            a = INT_MAX, b = INT_MIN;
            for (int y2 = std::max(0, y - 1); y2 <= std::min(n1 - 1, y + 1); ++y2)
              a = std::min(a, act_lo_[static_cast<std::size_t>(y2)]), b = std::max(b, act_hi_[static_cast<std::size_t>(y2)]);
            if (a <= b) a = std::max(0, a - 1), b = std::min(n0 - 1, b + 1);
          }
          auto& lo_out = act_next_lo_[static_cast<std::size_t>(y)];
          auto& hi_out = act_next_hi_[static_cast<std::size_t>(y)];
          lo_out = INT_MAX, hi_out = INT_MIN;
          if (a > b) continue;
          const std::int64_t base = (y + 1) * s1 + 1 + a, fl = b - a + 1;
          sc.tracked += fl;
          const T* __restrict q = p + base;
          const auto lateral = [=](std::int64_t i) {
            return wx * (q[i - 1] + q[i + 1]) + wy * (q[i - s1] + q[i + s1]) +
                   wxy * ((q[i - s1 - 1] + q[i - s1 + 1]) + (q[i + s1 - 1] + q[i + s1 + 1]));
          };
          const std::uint32_t e0 = row_irr_[static_cast<std::size_t>(y)], e1 = row_irr_[static_cast<std::size_t>(y) + 1];
          bool masked = false;
          for (auto e = e0; e < e1 && !masked; ++e) masked = irr_cell_[e] >= base && irr_cell_[e] < base + fl;
          if (!masked) {
            changed += static_cast<std::int64_t>(update<Level>(steady, count, base, fl, lateral, h, tol));
          } else {
            T* __restrict acc_row = acc.data();
#pragma omp simd
            for (std::int64_t i = 0; i < fl; ++i) acc_row[i] = lateral(i);
            for (auto e = e0; e < e1; ++e)
              if (irr_cell_[e] >= base && irr_cell_[e] < base + fl) acc_row[irr_cell_[e] - base] = masked_lateral<Level>(e);
            changed += static_cast<std::int64_t>(
                update<Level>(steady, count, base, fl, [acc_row](std::int64_t i) { return acc_row[i]; }, h, tol));
          }
          const T* __restrict pn = pos_next_.data() + base;
          const T* __restrict po = pos_.data() + base;
          int clo = INT_MAX, chi = INT_MIN;
#pragma omp simd reduction(min : clo) reduction(max : chi)
          for (int i = 0; i < static_cast<int>(fl); ++i) {
            const bool d = pn[i] != po[i];
            clo = std::min(clo, d ? i : INT_MAX), chi = std::max(chi, d ? i : INT_MIN);
          }
          if (clo <= chi) lo_out = a + clo, hi_out = a + chi;
        }
        continue;
      }
      // Chunks of rows: a chunk without masked connections fuses the lateral sum into the
      // update; the others write it to a buffer, patch the masked cells, then update.
      for (int cy = ya; cy < yb; cy += chunk_rows) {
        const int cyb = std::min(yb, cy + chunk_rows);
        const std::int64_t fs = (cy + 1) * s1 + 1, fl = (cyb - cy - 1) * s1 + n0;
        const std::int64_t base = zp * s2 + fs;
        const std::uint32_t e0 = row_irr_[static_cast<std::int64_t>(z) * n1 + cy];
        const std::uint32_t e1 = row_irr_[static_cast<std::int64_t>(z) * n1 + cyb];
        auto run = [&](auto lateral) {
          if (e0 == e1) return update<Level>(steady, count, base, fl, lateral, h, tol);
          T* __restrict a = acc.data();
#pragma omp simd
          for (std::int64_t i = 0; i < fl; ++i) a[i] = lateral(i);
          for (auto e = e0; e < e1; ++e) a[irr_cell_[e] - base] = has_z ? irr_val_[e] : masked_lateral<Level>(e);
          return update<Level>(steady, count, base, fl, [a](std::int64_t i) { return a[i]; }, h, tol);
        };
        if (has_z) {
          const T* __restrict l = lz + fs;
          const T* __restrict vm = vmz + fs;
          const T* __restrict vp = vpz + fs;
          changed += static_cast<std::int64_t>(run([=](std::int64_t i) { return l[i] + (vm[i] + vp[i]); }));
        } else {
          const T* __restrict p = pz + fs;
          changed += static_cast<std::int64_t>(run([=](std::int64_t i) {
            return wx * (p[i - 1] + p[i + 1]) + wy * (p[i - s1] + p[i + s1]) +
                   wxy * ((p[i - s1 - 1] + p[i - s1 + 1]) + (p[i + s1 - 1] + p[i + s1 + 1]));
          }));
        }
      }
      // Ghost columns between the rows were computed too: their activity is kept at 0
      // (periodic x ghosts are refreshed after the step), so they never count as changed
      // (3-D: zeroed before the update, so the update counted them against 0 as well).
      ghost_columns(zp, [&](std::int64_t gi) {
        if (count && changed_by(xi_[gi], T(0), tol)) --changed;
        xi_[gi] = 0;
        if (!has_z && !wrap_x) pos_next_[gi] = 0;
      });
    }
  }
  return static_cast<std::size_t>(changed);
}


// The level's entry points; every other kernel function is instantiated from them.
template std::size_t NetworkCore<float>::step_box<BINN_KERNEL_NS::Tag>(bool, bool, float, float);
template std::size_t NetworkCore<double>::step_box<BINN_KERNEL_NS::Tag>(bool, bool, double, double);
template std::size_t NetworkCore<float>::step_models<BINN_KERNEL_NS::Tag>(bool, bool, float, float);
template std::size_t NetworkCore<double>::step_models<BINN_KERNEL_NS::Tag>(bool, bool, double, double);

}  // namespace binn::lattice

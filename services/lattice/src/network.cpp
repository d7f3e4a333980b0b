#include "binn/lattice/network.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#if (defined(__AVX512F__) && defined(__AVX512VL__)) || defined(__BMI2__)
#include <immintrin.h>
#endif

#include "binn/lattice/error.hpp"
#include "kernels.hpp"

namespace binn::lattice {

template <class T>
Network<T>::Network(const Shape& shape, const ModelParams& params, const NeighbourhoodSpec& spec)
    : shape_(shape), params_(params), nb_(shape, spec) {
  init();
}

template <class T>
Network<T>::Network(const Shape& shape, const ModelParams& params, Neighbourhood nb)
    : shape_(shape), params_(params), nb_(std::move(nb)) {
  if (nb_.is_car() && (shape_.axes() != 3 || shape_.size(2) != nb_.planes()))
    throw ParameterError("car neighbourhood built for another lattice");
  init();
}

template <class T>
void Network<T>::init() {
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
  for (std::size_t i = 0; i < dix_.total(); ++i) blocked_[padded(i)] = 0;
  refresh_ghosts(pos_);
  if (has_neg_) init_neg();
  const auto reach = nb_.reach();
  const int F = shape_.axes();
  box_ = m == Model::Shunting && !nb_.is_car() && ((F == 2 && nb_.size() == 8 && reach[0] == 1 && reach[1] == 1) ||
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
    for (std::size_t i = 0; i < dix_.total(); ++i) inside_[padded(i)] = 1;
    refresh_ghosts(inside_);
    for (int z = 0; z < nb_.planes(); ++z)
      for (const auto& o : nb_.offsets(z)) {
        between_flat_.emplace_back();
        for (const auto& bc : o.between) between_flat_.back().push_back(pix_.offset(bc));
      }
  }
}

template <class T>
std::int64_t Network<T>::padded(std::size_t dense) const {
  return pix_.index(dix_.cell(static_cast<std::int64_t>(dense)));
}

template <class T>
void Network<T>::set_threads(int n, ThreadPolicy policy) {
  if (n < 1 || n > 1024) throw ParameterError("threads = " + std::to_string(n) + ": must be in [1, 1024]");
  threads_ = n;
  active_threads_ = n;
  adaptive_ = policy == ThreadPolicy::Adaptive;
  chooser_ = ThreadChooser(n);
}

template <class T>
void Network<T>::set_obstacles(std::span<const std::uint8_t> blocked) {
  if (blocked.size() != dix_.total())
    throw ParameterError("obstacles: " + std::to_string(blocked.size()) + " cells given, lattice has " +
                         std::to_string(dix_.total()));
  for (std::size_t i = 0; i < blocked.size(); ++i) {
    const auto p = padded(i);
    blocked_[p] = blocked[i] ? 1 : 0;
    set_input(p);
  }
  irregular_dirty_ = true;
  full_masks_ = true;
  dirty_.clear();
}

template <class T>
void Network<T>::set_obstacle(const Cell& c, bool b) {
  if (!shape_.contains(c)) throw ParameterError("obstacle cell outside the lattice");
  const auto p = pix_.index(c);
  if ((blocked_[p] != 0) == b) return;
  blocked_[p] = b ? 1 : 0;
  set_input(p);
  irregular_dirty_ = true;
  if (use_masks_ && !full_masks_) dirty_.push_back(c);
}

template <class T>
void Network<T>::set_target(const Cell& c, bool t) {
  if (!shape_.contains(c)) throw ParameterError("target cell outside the lattice");
  const auto p = pix_.index(c);
  target_[p] = t ? 1 : 0;
  set_input(p);
}

// eq. (2.4): I = E at a target, −E at an obstacle, 0 elsewhere; the box kernels read its
// sign (one byte instead of a T per neuron: 7 of the 24 bytes of traffic per update in double).
template <class T>
void Network<T>::set_input(std::int64_t p) {
  const std::int8_t sign = target_[p] ? 1 : (blocked_[p] ? -1 : 0);
  input_[p] = T(sign) * T(params_.E);
  sign_[p] = sign;
}

template <class T>
void Network<T>::clear_targets() {
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    const auto p = padded(i);
    if (target_[p]) set_target(dix_.cell(static_cast<std::int64_t>(i)), false);
  }
}

template <class T>
template <class V>
void Network<T>::refresh_ghosts(std::vector<V>& buf) const {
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

template <class T>
bool Network<T>::connection_legal(std::int64_t pi, std::size_t k) const {
  const Cell c = pix_.cell(pi);
  const auto& o = nb_.offsets(c[2])[k];
  if (!shape_.contains(shifted(shape_, c, o.delta))) return true;  // a zero ghost: adds nothing
  return between_clear(shape_, c, o, nb_.spec().corner_cutting,
                       [&](const Cell& m) { return blocked_[pix_.index(m)] != 0; });
}

// connection_legal() from the padded occupancy through flat offsets (blocked_'s periodic
// ghosts refreshed): the destination outside a non-periodic axis is a zero ghost (legal);
// otherwise every cell between must be free.
template <class T>
bool Network<T>::fast_legal(std::int64_t pi, std::size_t pb, std::size_t k) const {
  if (!inside_[pi + off_[pb + k]]) return true;
  for (const auto b : between_flat_[pb + k])
    if (blocked_[pi + b]) return false;
  return true;
}

template <class T>
void Network<T>::rebuild_masks_full() {
  mask_.assign(dix_.total(), 0);
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    if (!blocked_[padded(i)]) continue;
    const Cell b = dix_.cell(static_cast<std::int64_t>(i));
    update_masks(b);
  }
  full_masks_ = false;
}

// Recomputes, for every connection that passes between cells over `changed`, its mask bit.
template <class T>
void Network<T>::update_masks(const Cell& changed) {
  for (int z = 0; z < nb_.planes(); ++z) {
    const auto& offs = nb_.offsets(z);
    const std::size_t pb = plane_base(z);
    for (std::size_t k = 0; k < offs.size(); ++k)
      for (const auto& m : offs[k].between) {
        const Cell n = shifted(shape_, changed, {-m[0], -m[1], -m[2]});
        if (!shape_.contains(n) || (nb_.is_car() && n[2] != z)) continue;
        const auto pi = pix_.index(n);
        auto& bits = mask_[dix_.index(n)];
        const std::uint32_t bit = 1u << k;
        bits = fast_legal(pi, pb, k) ? (bits & ~bit) : (bits | bit);
      }
  }
}

// 3-D box kernel: the masked (illegal) connections of dense cell i in box order, from its
// 3×3×3 window of the padded occupancy (ghosts refreshed). A connection is masked when a cell
// between its ends is blocked; one to a destination outside a non-periodic axis is a zero
// ghost and stays legal (as fast_legal()).
template <class T>
std::uint32_t Network<T>::box_illegal(const Cell& c) const {
  const std::uint8_t* b = blocked_.data() + pix_.index(c);
  std::uint32_t occ = 0;
  for (int r = 0; r < 9; ++r) {  // a row's three occupancy bytes (0 or 1) in one 4-byte read
    std::uint32_t w;
    std::memcpy(&w, b + box_row_[static_cast<std::size_t>(r)], sizeof w);
#if defined(__BMI2__)
    occ |= _pext_u32(w, 0x00010101u) << (3 * r);
#else
    occ |= ((w & 1u) | ((w >> 7) & 2u) | ((w >> 14) & 4u)) << (3 * r);
#endif
  }
  std::uint32_t ill = 0;
  for (int r = 0; r < 9; ++r) ill |= box_row_dependents_[static_cast<std::size_t>(r * 8) + ((occ >> (3 * r)) & 7u)];
  return ill & ~box_ghost(c);
}

// The window positions of cell c whose connection ends in a zero ghost outside a non-periodic
// axis: such a connection stays legal.
template <class T>
std::uint32_t Network<T>::box_ghost(const Cell& c) const {
  std::uint32_t g = 0;
  for (int a = 0; a < 3; ++a)
    if (!shape_.axis(a).periodic) {
      if (c[a] == 0) g |= box_side_[static_cast<std::size_t>(2 * a)];
      if (c[a] == shape_.size(a) - 1) g |= box_side_[static_cast<std::size_t>(2 * a + 1)];
    }
  return g;
}

// The masks after occupancy changes. A cell that became blocked masks, in each neighbour's
// window, the connections it lies between: an OR into the neighbour's mask. Around a freed
// cell the masks are recomputed from the window, each once per round (another blocked cell may
// still mask the same connection), after every OR. A cell in dirty_ twice counts by its final
// state.
template <class T>
void Network<T>::update_box_masks() {
  if (++stamp_round_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    stamp_round_ = 1;
  }
  touched_.clear();
  const int n[3] = {shape_.size(0), shape_.size(1), shape_.size(2)};
  bool per[3];
  for (int a = 0; a < 3; ++a) per[a] = shape_.axis(a).periodic;
  auto along = [&](int a, int v) { return !per[a] ? v : v < 0 ? v + n[a] : v >= n[a] ? v - n[a] : v; };  // no division
  const std::int64_t s1 = dix_.stride(1), s2 = dix_.stride(2);
  std::int64_t off[27];  // dense offset of window position q
  for (int q = 0; q < 27; ++q) off[q] = (q % 3 - 1) + (q / 3 % 3 - 1) * s1 + (q / 9 - 1) * s2;
  // A cell this far from every face has its window inside the lattice and no neighbour on a
  // non-periodic face: no wrapping, no ghost connections to keep legal.
  auto deep = [&](const Cell& c) {
    for (int a = 0; a < 3; ++a) {
      const int m = per[a] ? 1 : 2;
      if (c[a] < m || c[a] > n[a] - 1 - m) return false;
    }
    return true;
  };
  for (const auto& c : dirty_) {
    const bool now_blocked = blocked_[static_cast<std::size_t>(pix_.index(c))] != 0;
    // Neighbour nb (dense index i) of c at window position q; near a face its ghost
    // connections stay legal (as box_illegal()).
    auto visit = [&](std::size_t i, int q, const Cell& nb, bool near_face) {
      if (now_blocked) {  // c sits at −d in the window of c + d
        const std::uint32_t bits = box_dependents_[static_cast<std::size_t>(26 - q)];
        mask_[i] |= near_face ? bits & ~box_ghost(nb) : bits;
      } else if (stamp_[i] != stamp_round_) {
        stamp_[i] = stamp_round_;
        touched_.push_back(nb);
      }
    };
    if (deep(c)) {
      const std::int64_t ci = dix_.index(c);
      for (int q = 0; q < 27; ++q)
        if (q != 13)
          visit(static_cast<std::size_t>(ci + off[q]), q, {c[0] + q % 3 - 1, c[1] + q / 3 % 3 - 1, c[2] + q / 9 - 1}, false);
      continue;
    }
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = along(2, c[2] + dz);
      if (z < 0 || z >= n[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = along(1, c[1] + dy);
        if (y < 0 || y >= n[1]) continue;
        const std::int64_t row = y * s1 + z * s2;
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;  // a cell's own occupancy masks none of its connections
          const int x = along(0, c[0] + dx);
          if (x < 0 || x >= n[0]) continue;
          visit(static_cast<std::size_t>(row + x), (dz + 1) * 9 + (dy + 1) * 3 + dx + 1, {x, y, z}, true);
        }
      }
    }
  }
  for (const auto& t : touched_) mask_[static_cast<std::size_t>(dix_.index(t))] = box_illegal(t);
}

template <class T>
void Network<T>::rebuild_irregular() {
  if (use_masks_) {
    refresh_ghosts(blocked_);
    if (inplace_ && full_masks_) {
      mask_.assign(dix_.total(), 0);
      for (std::size_t i = 0; i < dix_.total(); ++i) mask_[i] = box_illegal(dix_.cell(static_cast<std::int64_t>(i)));
      full_masks_ = false;
    } else if (inplace_) {
      update_box_masks();
    } else if (full_masks_) {
      rebuild_masks_full();
    } else {
      for (const auto& c : dirty_) update_masks(c);
    }
    dirty_.clear();
    if (!inplace_) irr_cell_.clear();  // the box kernel's lists are overwritten from the start
    irr_begin_.assign(1, 0);
    irr_k_.clear();
    const int n0 = shape_.size(0), n1 = shape_.size(1), n2 = shape_.size(2);
    const std::uint32_t all = inplace_ ? ((1u << 27) - 1u) & ~(1u << 13) : nb_.size() >= 32 ? ~0u : (1u << nb_.size()) - 1u;
    std::size_t i = 0;  // dense index, x fastest
    std::size_t k = 0;  // 3-D box kernel: masked cells so far, written to the scratch lists
    for (int z = 0; z < n2; ++z)
      for (int y = 0; y < n1; ++y) {
        row_irr_[static_cast<std::size_t>(z) * n1 + y] = static_cast<std::uint32_t>(inplace_ ? k : irr_cell_.size());
        const std::int64_t prow = pix_.index({0, y, z});  // padded index of the row's x = 0 (axis 0 has stride 1)
        std::uint32_t any = 0;  // most rows have no masked cell: skip them with one vectorised pass
        const std::uint32_t* row = mask_.data() + i;
#pragma omp simd reduction(| : any)
        for (int x = 0; x < n0; ++x) any |= row[x];
        if (!any) {
          i += static_cast<std::size_t>(n0);
          continue;
        }
        if (inplace_) {  // the lists grow by a row's room, then keep what it used (resized to k at the end)
          if (irr_cell_.size() < k + static_cast<std::size_t>(n0)) {
            irr_cell_.resize(k + static_cast<std::size_t>(n0));
            irr_legal_.resize(irr_cell_.size());
          }
          std::int64_t* __restrict cells = irr_cell_.data() + k;
          std::uint32_t* __restrict legal = irr_legal_.data() + k;
          std::size_t m = 0;
          for (int x0 = 0; x0 < n0; x0 += 64) {  // a bit per masked cell, then only the set bits visited
            const int len = std::min(64, n0 - x0);
            std::uint64_t set = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
            for (int j = 0; j < len; j += 8) {  // eight cells per compare
              const auto lanes = static_cast<__mmask8>((1u << std::min(8, len - j)) - 1u);
              const __m256i v = _mm256_maskz_loadu_epi32(lanes, row + x0 + j);
              set |= static_cast<std::uint64_t>(_mm256_test_epi32_mask(v, v)) << j;
            }
#else
            for (int j = 0; j < len; ++j) set |= static_cast<std::uint64_t>(row[x0 + j] != 0) << j;
#endif
            for (; set; set &= set - 1, ++m) {
              const int x = x0 + std::countr_zero(set);
              cells[m] = prow + x;
              legal[m] = ~row[x] & all;
            }
          }
          k += m;
          i += static_cast<std::size_t>(n0);
          continue;
        }
        for (int x = 0; x < n0; ++x, ++i) {
          const std::uint32_t bits = mask_[i];
          if (!bits) continue;
          irr_cell_.push_back(prow + x);
          const std::size_t pb = plane_base(z);
          for (std::uint32_t legal = ~bits & all; legal; legal &= legal - 1)  // set bits: legal
            irr_k_.push_back(static_cast<std::uint32_t>(pb + static_cast<std::size_t>(std::countr_zero(legal))));
          irr_begin_.push_back(static_cast<std::uint32_t>(irr_k_.size()));
        }
      }
    if (inplace_) {
      irr_cell_.resize(k);
      irr_legal_.resize(k);
    }
    row_irr_.back() = static_cast<std::uint32_t>(irr_cell_.size());
    irregular_dirty_ = false;
    return;
  }
  irr_cell_.clear();
  irr_begin_.assign(1, 0);
  irr_k_.clear();
  const int n0 = shape_.size(0), n1 = shape_.size(1), n2 = shape_.size(2);
  // Only a cell with a blocked cell within one offset can have a masked connection (the cells
  // between a cell and its neighbour lie inside the neighbourhood): mark those candidates first.
  std::vector<std::uint8_t> cand(dix_.total(), 0);
  if (!nb_.spec().corner_cutting) {
    for (std::size_t i = 0; i < dix_.total(); ++i) {
      if (!blocked_[padded(i)]) continue;
      const Cell b = dix_.cell(static_cast<std::int64_t>(i));
      // A cell c has a masked connection if some offset of c's plane has a blocked cell
      // between: c = b − between. Cover every plane's offsets (a car's differ per plane).
      for (int z = 0; z < nb_.planes(); ++z)
        for (const auto& o : nb_.offsets(z))
          for (const auto& m : o.between) {
            const Cell c = shifted(shape_, b, {-m[0], -m[1], -m[2]});
            if (shape_.contains(c)) cand[dix_.index(c)] = 1;
          }
    }
  }
  std::vector<std::uint32_t> legal;
  for (int z = 0; z < n2; ++z)
    for (int y = 0; y < n1; ++y) {
      row_irr_[static_cast<std::size_t>(z) * n1 + y] = static_cast<std::uint32_t>(irr_cell_.size());
      for (int x = 0; x < n0; ++x) {
        if (!cand[dix_.index({x, y, z})]) continue;
        const auto pi = pix_.index({x, y, z});
        legal.clear();
        const std::size_t pb = plane_base(z);
        for (std::size_t k = 0; k < nb_.size(); ++k)
          if (connection_legal(pi, k)) legal.push_back(static_cast<std::uint32_t>(pb + k));
        if (legal.size() == nb_.size()) continue;
        irr_cell_.push_back(pi);
        irr_k_.insert(irr_k_.end(), legal.begin(), legal.end());
        irr_begin_.push_back(static_cast<std::uint32_t>(irr_k_.size()));
      }
    }
  row_irr_.back() = static_cast<std::uint32_t>(irr_cell_.size());
  irregular_dirty_ = false;
}

// The kernels' per-thread buffers (they allocate nothing themselves, network_kernels.inc):
// box kernel: per thread of the step, the 3-D planes (V in four slots, L in two, [ξ]^+ of one;
// kept between steps: a fresh allocation per step cost page faults that were a third of the
// step time) and a chunk of rows; row kernel: per thread, a row of each lateral signal.
template <class T>
void Network<T>::prepare_scratch() {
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
std::size_t Network<T>::step(double h, double rel_tol) {
  if (!(h > 0.0)) throw ParameterError("step h = " + std::to_string(h) + ": must be > 0");
  if (irregular_dirty_) rebuild_irregular();
  const bool steady = std::isinf(h);
  const T hh = steady ? T(0) : T(h);
  const T tol = T(std::max(rel_tol, 0.0));
  const bool count = rel_tol >= 0.0;
  if (inplace_ && irr_val_.size() < irr_cell_.size()) irr_val_.resize(irr_cell_.size());
  const bool choose = adaptive_ && threads_ > 1;
  std::chrono::steady_clock::time_point t0;
  if (choose) {
    active_threads_ = chooser_.next();
    t0 = std::chrono::steady_clock::now();
  }
  prepare_scratch();
  std::size_t changed = 0;
  switch (isa_) {  // the kernels of this network's instruction-set level (docs/portability.md)
#if BINN_KERNELS_X86
    case Isa::V4:
      changed = box_ ? step_box<kernel_v4::Tag>(steady, count, hh, tol) : step_models<kernel_v4::Tag>(steady, count, hh, tol);
      break;
    case Isa::V3:
      changed = box_ ? step_box<kernel_v3::Tag>(steady, count, hh, tol) : step_models<kernel_v3::Tag>(steady, count, hh, tol);
      break;
#endif
    default:
      changed = box_ ? step_box<kernel_x86_64::Tag>(steady, count, hh, tol)
                     : step_models<kernel_x86_64::Tag>(steady, count, hh, tol);
  }
  if (choose) chooser_.took(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (inplace_) {
    refresh_ghosts(xi_);
    return changed;
  }
  refresh_ghosts(pos_next_);
  pos_.swap(pos_next_);
  if (has_neg_) {
    refresh_ghosts(neg_next_);
    neg_.swap(neg_next_);
  }
  return changed;
}

template <class T>
double Network<T>::gain_min_distance() const {
  double d_min = std::numeric_limits<double>::infinity();
  for (int z = 0; z < nb_.planes(); ++z)
    for (const auto& o : nb_.offsets(z)) d_min = std::min(d_min, o.distance);
  return d_min;
}

template <class T>
double Network<T>::gain() const {
  return params_.gain(nb_.inverse_distance_sum(), nb_.size(), gain_min_distance());
}

template <class T>
void Network<T>::init_neg() {
  for (std::size_t i = 0; i < dix_.total(); ++i) {
    const auto p = padded(i);
    neg_[p] = std::max(neg_threshold_ - xi_[p], T(0));
  }
  refresh_ghosts(neg_);
}

// The equations as printed, cell by cell with explicit coordinates: the naive reference for
// the kernels (which use the a, b form) and RKF45's right-hand side.
template <class T>
void Network<T>::derivative(std::span<const double> xi, std::span<double> dxi) const {
  BINN_ASSERT(xi.size() == dix_.total() && dxi.size() == dix_.total());
  const ModelParams& P = params_;
  const double A = P.A, B = P.B, D = P.D;
  const double sigma = static_cast<double>(neg_threshold_);
  auto plus = [](double a) { return std::max(a, 0.0); };
  auto minus = [](double a) { return std::max(-a, 0.0); };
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
      case Model::Shunting: d = -A * x + (B - x) * (plus(I) + ep) - (D + x) * minus(I); break;  // (2.7)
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
      case Model::MaxLateral: d = -A * x + (B - x) * plus(I) - (D + x) * minus(I) + A * emax; break;
    }
    dxi[i] = d;
  }
}

template <class T>
std::vector<double> Network<T>::activity() const {
  std::vector<double> out(dix_.total());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<double>(xi_[padded(i)]);
  return out;
}

template <class T>
void Network<T>::rest(std::span<const Cell> cells) {
  if (cells.empty()) return;
  for (const auto& c : cells) {
    if (!shape_.contains(c)) throw ParameterError("rest: cell outside the lattice");
    const auto p = pix_.index(c);
    xi_[static_cast<std::size_t>(p)] = T(0);
    if (!inplace_) pos_[static_cast<std::size_t>(p)] = T(0);
  }
  refresh_ghosts(xi_);
  if (has_neg_) init_neg();
}

template <class T>
void Network<T>::set_activity(std::span<const double> xi) {
  if (xi.size() != dix_.total()) throw ParameterError("activity: wrong number of cells");
  const bool clamp = bounded(params_.model);
  for (std::size_t i = 0; i < xi.size(); ++i) {
    const T v = T(clamp ? std::clamp(xi[i], -params_.D, params_.B) : xi[i]);
    xi_[padded(i)] = v;
    if (!inplace_) pos_[padded(i)] = std::max(v, T(0));
  }
  refresh_ghosts(inplace_ ? xi_ : pos_);
  if (has_neg_) init_neg();
}

template <class T>
void Network<T>::reset() {
  std::fill(xi_.begin(), xi_.end(), T(0));
  std::fill(pos_.begin(), pos_.end(), T(0));
  if (has_neg_) init_neg();
}

template <class T>
bool Network<T>::legal_move(const Cell& c, std::size_t k) const {
  const auto& o = nb_.offsets(c[2])[k];
  const Cell j = shifted(shape_, c, o.delta);
  if (!shape_.contains(j) || blocked_[pix_.index(j)]) return false;
  return between_clear(shape_, c, o, nb_.spec().corner_cutting,
                       [&](const Cell& m) { return blocked_[pix_.index(m)] != 0; });
}

template <class T>
Move Network<T>::next_move(const Cell& c) const {
  const bool down = descends(params_.model);                      // eq. (2.18)
  const bool weighted = params_.model == Model::MaxLateral;       // max_j w_ij ξ_j
  Move best{c, -1};
  T best_v = T(0), best_score = T(0);
  for (std::size_t k = 0; k < nb_.size(); ++k) {
    if (!legal_move(c, k)) continue;
    const Cell j = shifted(shape_, c, nb_.offsets(c[2])[k].delta);
    const T v = xi_[pix_.index(j)];
    const T score = down ? -v : (weighted ? w_[plane_base(c[2]) + k] * v : v);
    if (best.offset < 0 || score > best_score) {  // strict: ties keep the earlier offset
      best = {j, static_cast<int>(k)};
      best_v = v;
      best_score = score;
    }
  }
  const T here = xi_[pix_.index(c)];
  if (best.offset < 0 || !(down ? best_v < here : best_v > here)) return {c, -1};  // eq. (2.8), stay
  return best;
}

template <class T>
std::vector<Move> Network<T>::ranked_moves(const Cell& c) const {
  const bool down = descends(params_.model);
  const bool weighted = params_.model == Model::MaxLateral;
  struct Scored {
    Move m;
    T score, v;  // next_move's score and the raw activity it compares with staying
  };
  std::vector<Scored> moves;
  for (std::size_t k = 0; k < nb_.size(); ++k) {
    if (!legal_move(c, k)) continue;
    const Cell j = shifted(shape_, c, nb_.offsets(c[2])[k].delta);
    const T v = xi_[pix_.index(j)];
    moves.push_back({{j, static_cast<int>(k)}, down ? -v : (weighted ? w_[plane_base(c[2]) + k] * v : v), v});
  }
  std::stable_sort(moves.begin(), moves.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
  // Staying goes before the first move that is not strictly better than it (eq. 2.8).
  const T here = xi_[pix_.index(c)];
  std::vector<Move> out;
  bool stay_placed = false;
  for (const auto& s : moves) {
    if (!stay_placed && !(down ? s.v < here : s.v > here)) {
      out.push_back({c, -1});
      stay_placed = true;
    }
    out.push_back(s.m);
  }
  if (!stay_placed) out.push_back({c, -1});
  return out;
}

template class Network<float>;
template class Network<double>;

}  // namespace binn::lattice

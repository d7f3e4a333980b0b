// binn::lattice::Network's masks (NetworkCore, src/network_core.hpp): which connections are
// legal — a destination inside the lattice or a zero ghost, no blocked cell between its ends
// (corner cutting off) — kept per cell as bits, updated around each occupancy change, and the
// list of irregular cells the row kernel patches. Split from network.cpp (issue 19).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "binn/lattice/network.hpp"
#include "network_core.hpp"

namespace binn::lattice {

template <class T>
bool NetworkCore<T>::connection_legal(std::int64_t pi, std::size_t k) const {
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
bool NetworkCore<T>::fast_legal(std::int64_t pi, std::size_t pb, std::size_t k) const {
  if (!inside_[pi + off_[pb + k]]) return true;
  for (const auto b : between_flat_[pb + k])
    if (blocked_[pi + b]) return false;
  return true;
}

// Every cell's bits at once: what update_masks() around every blocked cell gives (fast_legal():
// a connection to a cell inside the lattice is masked when a cell between its ends is blocked),
// connection by connection a row at a time, a vectorised OR of the between cells' bytes (cell by
// cell through fast_legal() this was a quarter of a 256 × 256 network's first step).
template <class T>
void NetworkCore<T>::rebuild_masks_full() {
  mask_.assign(dix_.total(), 0);
  const int n0 = shape_.size(0), n1 = shape_.size(1), n2 = shape_.size(2);
  std::uint32_t* m = mask_.data();
  for (int z = 0; z < n2; ++z) {
    const int zp = nb_.is_car() ? z : 0;
    const std::size_t pb = plane_base(zp), nk = nb_.offsets(zp).size();
    for (int y = 0; y < n1; ++y, m += n0) {
      const std::int64_t row = pix_.index({0, y, z});  // axis 0 has stride 1
      for (std::size_t k = 0; k < nk; ++k) {
        const auto& bt = between_flat_[pb + k];
        if (bt.empty()) continue;
        const std::uint8_t* in = inside_.data() + row + off_[pb + k];
        if (bt.size() == 2) {  // no branch in the loop, so that it vectorises
          const std::uint8_t *b0 = blocked_.data() + row + bt[0], *b1 = blocked_.data() + row + bt[1];
          for (int x = 0; x < n0; ++x) m[x] |= static_cast<std::uint32_t>((in[x] != 0) & ((b0[x] | b1[x]) != 0)) << k;
        } else {
          for (int x = 0; x < n0; ++x) {
            std::uint8_t any = 0;
            for (const auto b : bt) any |= blocked_[static_cast<std::size_t>(row + x + b)];
            m[x] |= static_cast<std::uint32_t>((in[x] != 0) & (any != 0)) << k;
          }
        }
      }
    }
  }
  full_masks_ = false;
}

// Recomputes, for every connection that passes between cells over `changed`, its mask bit.
template <class T>
void NetworkCore<T>::update_masks(const Cell& changed) {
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
std::uint32_t NetworkCore<T>::box_illegal(const Cell& c) const {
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
std::uint32_t NetworkCore<T>::box_ghost(const Cell& c) const {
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
void NetworkCore<T>::update_box_masks() {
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
void NetworkCore<T>::rebuild_irregular() {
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
    // Room for the lists at once on the first build (grown by push_back, their copies were a tenth
    // of a first step); later rebuilds (obstacles changed) keep the capacity they have.
    if (!inplace_ && irr_k_.capacity() == 0) {
      std::size_t masked = 0;
      const std::uint32_t* mk = mask_.data();
#pragma omp simd reduction(+ : masked)
      for (std::size_t j = 0; j < mask_.size(); ++j) masked += mk[j] != 0;
      irr_cell_.reserve(masked), irr_begin_.reserve(masked + 1), irr_k_.reserve(masked * nb_.size());
    }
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
    ++irr_version_;  // the far field re-reads the list (network_far.cpp)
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
  ++irr_version_;  // the far field re-reads the list (network_far.cpp)
}


template bool NetworkCore<float>::connection_legal(std::int64_t, std::size_t) const;
template bool NetworkCore<double>::connection_legal(std::int64_t, std::size_t) const;
template bool NetworkCore<float>::fast_legal(std::int64_t, std::size_t, std::size_t) const;
template bool NetworkCore<double>::fast_legal(std::int64_t, std::size_t, std::size_t) const;
template void NetworkCore<float>::rebuild_masks_full();
template void NetworkCore<double>::rebuild_masks_full();
template void NetworkCore<float>::update_masks(const Cell&);
template void NetworkCore<double>::update_masks(const Cell&);
template std::uint32_t NetworkCore<float>::box_illegal(const Cell&) const;
template std::uint32_t NetworkCore<double>::box_illegal(const Cell&) const;
template std::uint32_t NetworkCore<float>::box_ghost(const Cell&) const;
template std::uint32_t NetworkCore<double>::box_ghost(const Cell&) const;
template void NetworkCore<float>::update_box_masks();
template void NetworkCore<double>::update_box_masks();
template void NetworkCore<float>::rebuild_irregular();
template void NetworkCore<double>::rebuild_irregular();

}  // namespace binn::lattice

// The settle's fast start (binn/lattice/presolve.hpp): a label-setting pass, then Gauss–Seidel
// sweeps on the decay ratios along the tree of largest inputs. docs/performance.md ("Time to a
// settled landscape") has the measurements and why a local iteration needs as many steps as
// the map is deep.
#include "binn/lattice/presolve.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {

// The label-setting pass's estimate of a neighbour j still to be set: it will hold about
// (B/A)(1 + γ)(its input so far + w ξ_i) — the linearised far field of eq. (2.7), its own
// further neighbours counted as γ more. Any value gives the same fixed point (the sweeps
// correct it); 0.4 took the fewest sweeps on Boston_2_256 (docs/performance.md).
constexpr double kLookahead = 0.4;
// The descendants are solved with the cell (implicitly) while B·C < kImplicitBelow·K, so the
// denominator stays positive with room; otherwise they are taken at their current values.
constexpr double kImplicitBelow = 0.5;
constexpr int kMaxSweeps = 200;
// Positive doubles order like their bits: dropping this many leaves four label-setting buckets
// per factor of two.
constexpr int kKeyShift = 50;
inline std::uint32_t key_of(double x) { return static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(x) >> kKeyShift); }

using Index = std::int32_t;

}  // namespace

PresolveResult presolve_steady(const Shape& shape, std::span<const std::uint8_t> blocked, std::span<const Cell> targets,
                               const ModelParams& params, const Neighbourhood& nb, double tolerance, double min_activity) {
  PresolveResult out;
  const Indexer ix(shape);
  if (blocked.size() != ix.total()) throw ParameterError("presolve: occupancy size does not match the lattice");
  if (shape.axes() != 2) return out.why_not = "not a 2-D lattice", out;
  if (shape.axis(0).periodic || shape.axis(1).periodic) return out.why_not = "a periodic axis", out;
  if (nb.is_car()) return out.why_not = "a car's neighbourhood", out;
  if (params.model != Model::Shunting) return out.why_not = std::string("model ") + to_string(params.model) + " (only shunting)", out;
  if (targets.empty()) return out.why_not = "no target", out;
  const auto& offs = nb.offsets(0);
  const int K = static_cast<int>(offs.size());
  if (K == 0 || K > 32) return out.why_not = "a neighbourhood of more than 32 connections", out;
  const double A = params.A, B = params.B, D = params.D, E = params.E;
  int pad = 0;
  double wsum = 0;
  std::vector<double> w;  // eq. (2.6) per connection k
  for (const auto& o : offs) {
    pad = std::max({pad, std::abs(o.delta[0]), std::abs(o.delta[1])});
    w.push_back(connection_weight(params, o.distance));
    wsum += w.back();
  }
  // An obstacle's activity is (B·L − D·E)/(A + L + E) with L ≤ Σw·B: never positive, so its
  // [ξ]^+ is 0 and it drops out of every neighbour's sum.
  if (!(B * B * wsum < D * E)) return out.why_not = "B²·Σw ≥ D·E (an obstacle's activity could turn positive)", out;
  const int n0 = shape.size(0), n1 = shape.size(1);
  const std::int64_t stride = n0 + 2 * pad, total = stride * (n1 + 2 * pad);
  if (total >= std::numeric_limits<Index>::max() / 2) return out.why_not = "a lattice of more than 2^30 cells", out;
  const auto at = [&](int x, int y) { return static_cast<Index>((y + pad) * stride + x + pad); };
  std::vector<Index> off;  // padded flat offset per connection k
  for (const auto& o : offs) off.push_back(static_cast<Index>(o.delta[1] * stride + o.delta[0]));
  const auto sz = static_cast<std::size_t>(total);
  std::vector<std::uint8_t> free(sz, 0);  // inside and not blocked
  for (int y = 0; y < n1; ++y)
    for (int x = 0; x < n0; ++x) free[static_cast<std::size_t>(at(x, y))] = blocked[static_cast<std::size_t>(ix.index({x, y, 0}))] ? 0 : 1;
  // Connection k of a cell (free or blocked) reaches a free cell with no blocked or outside
  // cell between its ends (corner cutting: none): the network's masks (network_masks.cpp). One
  // to an outside cell is a zero ghost: it adds nothing either way.
  const bool cut = nb.spec().corner_cutting;
  std::vector<Index> between;             // connection k's between cells as flat offsets:
  std::vector<std::size_t> between_at{0};  // [between_at[k], between_at[k + 1])
  for (const auto& o : offs) {
    if (!cut)
      for (const auto& b : o.between) between.push_back(static_cast<Index>(b[1] * stride + b[0]));
    between_at.push_back(between.size());
  }
  std::vector<std::uint32_t> legal(sz, 0);
  for (int y = 0; y < n1; ++y)
    for (int x = 0; x < n0; ++x) {
      const Index i = at(x, y);
      std::uint32_t m = 0;
      for (int k = 0; k < K; ++k) {
        bool ok = free[static_cast<std::size_t>(i + off[static_cast<std::size_t>(k)])] != 0;
        for (auto e = between_at[static_cast<std::size_t>(k)]; ok && e < between_at[static_cast<std::size_t>(k) + 1]; ++e)
          ok = free[static_cast<std::size_t>(i + between[e])] != 0;
        m |= ok ? 1u << k : 0u;
      }
      legal[static_cast<std::size_t>(i)] = m;
    }
  std::vector<std::uint8_t> is_target(sz, 0);
  for (const auto& t : targets) {
    if (!shape.contains(t)) throw ParameterError("presolve: a target outside the lattice");
    const auto p = static_cast<std::size_t>(at(t[0], t[1]));
    if (!free[p]) return out.why_not = "a target on an obstacle", out;
    is_target[p] = 1;
  }

  // 1. Label-setting: every cell a target reaches, in decreasing tentative activity (a bucket
  // queue of quarter octaves, first in first out within one; a target first). A cell's tentative value comes
  // from its set neighbours (lacc = Σ w ξ_j); when it is set, its value also counts its unset
  // neighbours by the estimate above. Its parent: the set neighbour of largest input w ξ_j.
  std::vector<double> gv(sz, 0.0), lacc(sz, 0.0);
  std::vector<Index> gpar(sz, -1), order;
  std::vector<std::uint8_t> done(sz, 0);
  std::vector<std::int32_t> cur_bucket(sz, -1);
  order.reserve(sz);
  {
    // Keyed by lacc, not by the tentative value B·lacc/(A + lacc): the same order (it rises with
    // lacc), without a division per update. lacc ≤ Σw·B; below min_activity·A/B nothing counts.
    const std::uint32_t top_key = key_of(wsum * B);
    const auto buckets = static_cast<std::int32_t>(top_key - key_of(min_activity * A / B) + 2);
    std::vector<std::int32_t> head(static_cast<std::size_t>(buckets), -1), tail(static_cast<std::size_t>(buckets), -1);
    std::vector<Index> node_cell;
    std::vector<std::int32_t> node_next;
    node_cell.reserve(4 * sz), node_next.reserve(4 * sz);
    std::int32_t top = 0;
    const auto push = [&](Index c, std::int32_t b) {
      const auto id = static_cast<std::int32_t>(node_cell.size());
      node_cell.push_back(c), node_next.push_back(-1);
      auto& t = tail[static_cast<std::size_t>(b)];
      (t < 0 ? head[static_cast<std::size_t>(b)] : node_next[static_cast<std::size_t>(t)]) = id;
      t = id;
      cur_bucket[static_cast<std::size_t>(c)] = b;
    };
    const double c_est = (B / A) * (1.0 + kLookahead);
    const auto set = [&](Index i) {
      const auto si = static_cast<std::size_t>(i);
      const double ip = is_target[si] ? E : 0.0, ln = lacc[si];
      double al = 0, cc = 0, best = 0;
      Index bp = -1;
      for (std::uint32_t m = legal[si]; m; m &= m - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        const auto sj = static_cast<std::size_t>(i + off[k]);
        if (done[sj]) {
          const double t = w[k] * gv[sj];
          if (t > best) best = t, bp = i + off[k];
        } else {
          al += w[k] * c_est * lacc[sj];
          cc += w[k] * c_est * w[k];
        }
      }
      const double kk = A + ip + ln;
      // eq. (2.7) at rest, ξ_i(A + [I]^+ + L) = B([I]^+ + L), with L = ln + al + cc·ξ_i.
      const double x = B * cc < kImplicitBelow * kk ? B * (ip + ln + al) / (kk + al - B * cc) : B * (ip + ln) / kk;
      gv[si] = x;
      done[si] = 1;
      gpar[si] = is_target[si] ? -1 : bp;
      order.push_back(i);
      for (std::uint32_t m = legal[si]; m; m &= m - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        const Index j = i + off[k];
        const auto sj = static_cast<std::size_t>(j);
        if (done[sj]) continue;
        lacc[sj] += w[k] * x;
        const std::uint32_t kj = key_of(lacc[sj]);
        const std::int32_t b = std::clamp(kj >= top_key ? 0 : static_cast<std::int32_t>(top_key - kj), top, buckets - 1);
        if (cur_bucket[sj] != b) push(j, b);
      }
    };
    for (const auto& t : targets) push(at(t[0], t[1]), 0);
    for (top = 0; top < buckets; ++top)
      for (std::int32_t id = head[static_cast<std::size_t>(top)]; id >= 0; id = node_next[static_cast<std::size_t>(id)]) {
        const Index c = node_cell[static_cast<std::size_t>(id)];
        if (!done[static_cast<std::size_t>(c)] && cur_bucket[static_cast<std::size_t>(c)] == top) set(c);
      }
  }

  // 2. Sweeps over the positions q = 0 … n−1 of that order (a parent always before its child).
  // A neighbour at an earlier position is updated in this sweep; one at a later position is not
  // yet, and its current value is its stored one times the factor fc = new / old of its nearest
  // updated ancestor — or, when that chain reaches the cell being updated, it is a descendant
  // and scales with it (the implicit part, C). Order and tree are fixed, so each connection's
  // class and ancestor are found once. Slot n is a sentinel with fc = 1 (no updated ancestor).
  const auto n = static_cast<Index>(order.size());
  const auto sn = static_cast<std::size_t>(n);
  std::vector<Index> posof(sz, -1);
  for (Index q = 0; q < n; ++q) posof[static_cast<std::size_t>(order[static_cast<std::size_t>(q)])] = q;
  std::vector<Index> nq(sn * static_cast<std::size_t>(K), 0);   // neighbour's position
  std::vector<Index> anc(sn * static_cast<std::size_t>(K), n);  // later neighbour: its ancestor's position
  std::vector<std::uint32_t> lower(sn), later(sn), below(sn);   // bit k: earlier / later, not below / below
  std::vector<Index> self(sn);                                   // the parent's position (n: a root, a target)
  std::vector<double> v(sn + 1, 0.0), fc(sn + 1, 1.0);
  {
    std::vector<Index> par(sn);
    for (Index q = 0; q < n; ++q) {
      const auto g = gpar[static_cast<std::size_t>(order[static_cast<std::size_t>(q)])];
      par[static_cast<std::size_t>(q)] = g >= 0 ? posof[static_cast<std::size_t>(g)] : -1;
    }
    for (Index q = 0; q < n; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const Index i = order[sq];
      self[sq] = par[sq] >= 0 ? par[sq] : n;
      v[sq] = gv[static_cast<std::size_t>(i)];
      for (std::uint32_t m = legal[static_cast<std::size_t>(i)]; m; m &= m - 1) {
        const int k = std::countr_zero(m);
        const auto slot = sq * static_cast<std::size_t>(K) + static_cast<std::size_t>(k);
        const Index j = posof[static_cast<std::size_t>(i + off[static_cast<std::size_t>(k)])];
        nq[slot] = j;
        if (j < q) {
          lower[sq] |= 1u << k;
          continue;
        }
        Index b = par[static_cast<std::size_t>(j)];
        while (b > q) b = par[static_cast<std::size_t>(b)];
        if (b == q) below[sq] |= 1u << k;
        else later[sq] |= 1u << k, anc[slot] = b >= 0 ? b : n;
      }
    }
  }
  double max_change = 1.0;
  while (max_change > tolerance && out.sweeps < kMaxSweeps) {
    ++out.sweeps;
    double mr = 0;
    for (Index q = 0; q < n; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const std::size_t base = sq * static_cast<std::size_t>(K);
      const double vs = v[sq], vo = vs * fc[static_cast<std::size_t>(self[sq])];
      double ln = 0, cc = 0;
      for (std::uint32_t m = lower[sq]; m; m &= m - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        ln += w[k] * v[static_cast<std::size_t>(nq[base + k])];
      }
      for (std::uint32_t m = later[sq]; m; m &= m - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        ln += w[k] * v[static_cast<std::size_t>(nq[base + k])] * fc[static_cast<std::size_t>(anc[base + k])];
      }
      for (std::uint32_t m = below[sq]; m; m &= m - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        cc += w[k] * v[static_cast<std::size_t>(nq[base + k])];
      }
      const double ip = self[sq] == n ? E : 0.0, kk = A + ip + ln;  // a root is a target
      // eq. (2.7) at rest with the descendants' input C·ξ_i, C = cc / ξ_i(stored):
      // ξ_i(K + C·ξ_i) = B([I]^+ + ln + C·ξ_i), linearised in the denominator at the current
      // value; solved for the factor f = ξ_i(new) / ξ_i(stored) with one division.
      double f;
      if (B * cc < kImplicitBelow * kk * vs) {
        f = B * (ip + ln) / (kk * vs + (vo - B) * cc);
      } else {
        ln += cc * (vo / vs);
        f = B * (ip + ln) / ((A + ip + ln) * vs);
      }
      const double xn = f * vs, r = std::abs(xn - vo);
      if (r > mr * xn) mr = r / xn;
      fc[sq] = f;
      v[sq] = xn;
    }
    max_change = mr;
  }
  out.max_change = max_change;
  for (Index q = 0; q < n; ++q) gv[static_cast<std::size_t>(order[static_cast<std::size_t>(q)])] = v[static_cast<std::size_t>(q)];

  // The dense landscape: the solved cells, 0 where no way reaches a target, and each obstacle's
  // own equilibrium (eq. 2.7 with I = −E) from its free neighbours, so that the step confirming
  // the settle finds nothing to change there either.
  out.activity.assign(ix.total(), 0.0);
  double lowest = std::numeric_limits<double>::infinity();
  for (int y = 0; y < n1; ++y)
    for (int x = 0; x < n0; ++x) {
      const Index i = at(x, y);
      const auto si = static_cast<std::size_t>(i);
      double val = gv[si];
      if (done[si]) {
        lowest = std::min(lowest, val);
      } else if (!free[si]) {
        double l = 0;
        for (std::uint32_t m = legal[si]; m; m &= m - 1) {
          const auto k = static_cast<std::size_t>(std::countr_zero(m));
          l += w[k] * gv[static_cast<std::size_t>(i + off[k])];
        }
        val = (B * l - D * E) / (A + l + E);
      }
      out.activity[static_cast<std::size_t>(ix.index({x, y, 0}))] = val;
    }
  if (!(lowest >= min_activity)) {
    out.activity.clear();
    out.why_not = "the landscape reaches below min_activity (where the far field takes over: docs/numerics.md)";
    return out;
  }
  out.used = true;
  return out;
}

}  // namespace binn::lattice

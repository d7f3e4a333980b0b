// The settle's fast start (binn/lattice/presolve.hpp): a label-setting pass, then Gauss–Seidel
// sweeps on the decay ratios along the tree of largest inputs. docs/performance.md ("Time to a
// settled landscape") has the measurements and why a local iteration needs as many steps as
// the map is deep.
#include "binn/lattice/presolve.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>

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
                               const ModelParams& params, const Neighbourhood& nb, double tolerance, double min_activity,
                               const std::function<void(int, double)>& on_sweep) {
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
  // Connection by connection, a row at a time (a vectorised AND of the end's and the between
  // cells' free bytes; cell by cell with a loop per connection this was most of the set-up).
  for (int k = 0; k < K; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    std::vector<Index> check{off[sk]};
    check.insert(check.end(), between.begin() + static_cast<std::ptrdiff_t>(between_at[sk]), between.begin() + static_cast<std::ptrdiff_t>(between_at[sk + 1]));
    for (int y = 0; y < n1; ++y) {
      const std::size_t row = static_cast<std::size_t>(at(0, y));
      std::uint32_t* lg = legal.data() + row;
      const std::uint8_t* fr = free.data() + row;
      if (check.size() == 1) {
        const std::uint8_t* a = fr + check[0];
        for (int x = 0; x < n0; ++x) lg[x] |= static_cast<std::uint32_t>(a[x]) << k;
      } else if (check.size() == 3) {
        const std::uint8_t *a = fr + check[0], *b = fr + check[1], *c = fr + check[2];
        for (int x = 0; x < n0; ++x) lg[x] |= static_cast<std::uint32_t>(a[x] & b[x] & c[x]) << k;
      } else {
        for (int x = 0; x < n0; ++x) {
          std::uint8_t ok = 1;
          for (const Index c : check) ok &= fr[static_cast<std::ptrdiff_t>(x) + c];
          lg[x] |= static_cast<std::uint32_t>(ok) << k;
        }
      }
    }
  }
  std::vector<std::uint8_t> is_target(sz, 0);
  for (const auto& t : targets) {
    if (!shape.contains(t)) throw ParameterError("presolve: a target outside the lattice");
    const auto p = static_cast<std::size_t>(at(t[0], t[1]));
    if (!free[p]) return out.why_not = "a target on an obstacle", out;
    is_target[p] = 1;
  }

  // The reverse of each connection (a neighbour's connection back), for the classes below.
  std::vector<int> reverse(static_cast<std::size_t>(K), -1);
  for (int k = 0; k < K; ++k)
    for (int r = 0; r < K; ++r)
      if (off[static_cast<std::size_t>(r)] == -off[static_cast<std::size_t>(k)]) reverse[static_cast<std::size_t>(k)] = r;
  if (std::find(reverse.begin(), reverse.end(), -1) != reverse.end()) return out.why_not = "an asymmetric neighbourhood", out;

  // 1. Label-setting: every cell a target reaches gets a position q = 0, 1, … in decreasing
  // tentative activity (a bucket queue of quarter octaves, first in first out within one; the
  // targets first). A cell's tentative value comes from its set neighbours (lacc = Σ w ξ_j); when
  // it is set, its value also counts its unset neighbours by the estimate above, and its parent
  // is the set neighbour of largest input w ξ_j.
  //
  // 2. Then Gauss–Seidel sweeps over the positions: a parent always comes before its child. In
  // a sweep, a neighbour at an earlier position is updated already; one at a later position is
  // not yet, and its current value is its stored one times the factor fc = new / old of its
  // nearest updated ancestor — or, when that chain reaches the cell being updated, it is a
  // descendant and scales with it (the implicit part, C). Order and tree are fixed, so each
  // connection's class and ancestor are found once, here: when a cell is set, for each set
  // neighbour (earlier) and, seen from that neighbour, for the new cell (later). The arrays by
  // position grow as cells are set; "no ancestor" is S while they do, then position n, a
  // sentinel with fc = 1 and value 0.
  //
  // Each position has K slots, one per legal connection, in the order the sweep sums them: from
  // the bottom its earlier neighbours (connection k ascending), then the later ones that are not
  // its descendants; from the top down its descendants (those two in the order they are set). A
  // sweep reads them in two counted loops; with a loop per class over the bits of a mask (k
  // ascending in each) the sweeps took 16–20 % longer.
  constexpr Index S = std::numeric_limits<Index>::max();
  const auto Ks = static_cast<std::size_t>(K);
  // By slot: the neighbour's position, its ancestor's (the sentinel for an earlier neighbour; not
  // used for a descendant), the connection.
  // Each is written before it is read (the counts say which are), so they are left uninitialised.
  // 16 bits, not 8: a store through a byte type may alias anything, and the pass reloaded around it.
  const std::unique_ptr<Index[]> nq(new Index[sz * Ks]), anc(new Index[sz * Ks]);
  const std::unique_ptr<std::uint16_t[]> ck(new std::uint16_t[sz * Ks]);
  // By position: the slots from the bottom (earlier and later neighbours) and from the top
  // (descendants), set when the cell is (so left uninitialised too).
  const std::unique_ptr<std::uint16_t[]> n_up(new std::uint16_t[sz]), n_below(new std::uint16_t[sz]);
  std::vector<Index> self;                      // by position: the parent's (S: none, a target)
  std::vector<double> v;                        // by position: the activity
  std::vector<double> lacc(sz, 0.0);
  std::vector<Index> pos(sz, -1), order;  // by cell: its position (−1: not set); by position: the cell
  std::vector<std::int32_t> queued(sz, -1);  // the bucket a cell waits in
  order.reserve(sz);  // reserved, not touched: a large map whose pass stops early costs little
  self.reserve(sz), v.reserve(sz + 1);
  {
    // Keyed by lacc, not by the tentative value B·lacc/(A + lacc): the same order (it rises with
    // lacc), without a division per update. A cell's key is at most kWindow − 1 buckets below
    // the one being emptied (a neighbour gets at least w_min·ξ from it), so kWindow buckets in a
    // ring hold them all.
    constexpr std::int32_t kWindow = 64;
    const std::uint32_t top_key = key_of(wsum * B);
    std::vector<std::vector<Index>> ring(kWindow);
    std::int32_t top = 0, last = 0;
    const auto push = [&](Index c, std::int32_t b) {
      ring[static_cast<std::size_t>(b % kWindow)].push_back(c);
      queued[static_cast<std::size_t>(c)] = b;
      last = std::max(last, b);
    };
    const double c_est = (B / A) * (1.0 + kLookahead);
    const auto set = [&](Index i) {
      const auto si = static_cast<std::size_t>(i);
      const double ip = is_target[si] ? E : 0.0, ln = lacc[si];
      double al = 0, cc = 0, best = 0;
      Index bp = -1;
      const std::uint32_t lm = legal[si];
      std::uint32_t setm = 0;
      for (std::uint32_t m = lm; m; m &= m - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        const auto sj = static_cast<std::size_t>(i + off[k]);
        if (pos[sj] >= 0) {
          setm |= 1u << k;
          const double t = w[k] * v[static_cast<std::size_t>(pos[sj])];
          if (t > best) best = t, bp = pos[sj];
        } else {
          al += w[k] * lacc[sj];
          cc += w[k] * w[k];
        }
      }
      al *= c_est, cc *= c_est;
      const double kk = A + ip + ln;
      // eq. (2.7) at rest, ξ_i(A + [I]^+ + L) = B([I]^+ + L), with L = ln + al + cc·ξ_i.
      const double x = B * cc < kImplicitBelow * kk ? B * (ip + ln + al) / (kk + al - B * cc) : B * (ip + ln) / kk;
      const auto q = static_cast<Index>(order.size());
      const auto sq = static_cast<std::size_t>(q);
      order.push_back(i);
      pos[si] = q;
      v.push_back(x);
      const Index parent = is_target[si] ? -1 : bp;
      self.push_back(parent >= 0 ? parent : S);
      n_below[sq] = 0;
      std::uint16_t nl = 0;  // q's earlier neighbours so far
      for (std::uint32_t m = setm; m; m &= m - 1) {  // set before: an earlier neighbour of q; q is a later one of p
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        const Index p = pos[static_cast<std::size_t>(i + off[k])];
        const std::size_t e = sq * Ks + nl++;
        nq[e] = p, anc[e] = S, ck[e] = static_cast<std::uint16_t>(k);  // no ancestor: fc = 1
        const auto r = static_cast<std::uint16_t>(reverse[k]);
        const auto sp = static_cast<std::size_t>(p);
        const std::size_t pb = sp * Ks;
        Index b = parent;  // q's nearest ancestor at or before p
        while (b > p) b = self[static_cast<std::size_t>(b)] == S ? -1 : self[static_cast<std::size_t>(b)];
        if (b == p) {  // a descendant of p: from the top down
          const std::size_t d = pb + Ks - 1 - n_below[sp]++;
          nq[d] = q, ck[d] = r;
        } else {  // a later neighbour of p, not its descendant: after the earlier ones
          const std::size_t d = pb + n_up[sp]++;
          nq[d] = q, anc[d] = b >= 0 ? b : S, ck[d] = r;
        }
      }
      for (std::uint32_t m = lm & ~setm; m; m &= m - 1) {  // not set yet: its input grows
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        const Index j = i + off[k];
        const auto sj = static_cast<std::size_t>(j);
        lacc[sj] += w[k] * x;
        const std::uint32_t kj = key_of(lacc[sj]);
        const std::int32_t b = std::clamp(kj >= top_key ? 0 : static_cast<std::int32_t>(top_key - kj), top, top + kWindow - 1);
        if (queued[sj] != b) push(j, b);
      }
      n_up[sq] = nl;  // the later neighbours' slots follow
    };
    for (const auto& t : targets) push(at(t[0], t[1]), 0);
    // The values fall in this order: once one is below min_activity the far field would be
    // needed, and the pass stops there instead of setting the rest of a large map.
    bool too_low = false;
    for (top = 0; top <= last && !too_low; ++top) {
      auto& bucket = ring[static_cast<std::size_t>(top % kWindow)];
      for (std::size_t h = 0; h < bucket.size() && !too_low; ++h) {  // grows while emptied: first in, first out
        const Index c = bucket[h];
        if (pos[static_cast<std::size_t>(c)] < 0 && queued[static_cast<std::size_t>(c)] == top) {
          set(c);
          too_low = v[order.size() - 1] < min_activity;
        }
      }
      bucket.clear();
    }
    if (too_low) return out.why_not = "the landscape reaches below min_activity (where the far field takes over: docs/numerics.md)", out;
  }
  const auto n = static_cast<Index>(order.size());
  for (auto& a : self) a = a == S ? n : a;
  for (Index q = 0; q < n; ++q) {
    const auto sq = static_cast<std::size_t>(q);
    for (std::size_t e = sq * Ks, end = e + n_up[sq]; e < end; ++e) anc[e] = anc[e] == S ? n : anc[e];
  }
  v.push_back(0.0);
  // By position: new / old in this sweep. In lacc's memory, which the pass no longer needs (n + 1
  // ≤ its padded size): two arrays of the map's size fewer to allocate and fault in per plan.
  const std::span<double> fc(lacc.data(), static_cast<std::size_t>(n) + 1);
  std::fill(fc.begin(), fc.end(), 1.0);
  double max_change = 1.0;
  while (max_change > tolerance && out.sweeps < kMaxSweeps) {
    ++out.sweeps;
    double mr = 0;
    for (Index q = 0; q < n; ++q) {
      const auto sq = static_cast<std::size_t>(q);
      const std::size_t base = sq * Ks;
      const double vs = v[sq], vo = vs * fc[static_cast<std::size_t>(self[sq])];
      double ln = 0, cc = 0;
      // The earlier neighbours, then the later ones (an earlier one's ancestor is the sentinel,
      // fc = 1: the same sum bit for bit as a loop of its own, one loop fewer).
      const std::size_t e2 = base + n_up[sq];
      for (std::size_t e = base; e < e2; ++e) ln += w[ck[e]] * v[static_cast<std::size_t>(nq[e])] * fc[static_cast<std::size_t>(anc[e])];
      for (std::size_t e = base + Ks - n_below[sq]; e < base + Ks; ++e) cc += w[ck[e]] * v[static_cast<std::size_t>(nq[e])];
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
    if (on_sweep) on_sweep(out.sweeps, max_change);
  }
  out.max_change = max_change;
  std::fill(lacc.begin(), lacc.end(), 0.0);  // the activity by cell, in lacc's memory again
  const std::vector<double>& gv = lacc;
  for (Index q = 0; q < n; ++q) lacc[static_cast<std::size_t>(order[static_cast<std::size_t>(q)])] = v[static_cast<std::size_t>(q)];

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
      if (pos[si] >= 0) {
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

// The settle's fast start (binn/lattice/presolve.hpp): a label-setting pass, then Gauss–Seidel
// sweeps on the decay ratios along the tree of largest inputs. docs/performance.md ("Time to a
// settled landscape") has the measurements and why a local iteration needs as many steps as
// the map is deep.
#include "binn/lattice/presolve.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <thread>

#include <omp.h>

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

// The presolve's arrays, kept per thread between calls: freed and allocated again, a plan's
// arrays came back from the system as fresh pages — ~1,000 page faults (~3.5 ms on this VM) of
// Boston's ~18 ms when plans alternated with other work (glibc gives a large freed block back).
// Each array only grows; its contents are written before they are read (or filled here).
struct Workspace {
  std::vector<std::uint8_t> free, is_target;
  std::vector<std::uint32_t> legal;
  std::vector<Index> nq, anc, order, self, pos, queued, last_nb, far;
  std::vector<std::uint16_t> ck, n_up, n_below, seen;
  std::vector<double> v, lacc, lane_mem;
  std::vector<std::vector<Index>> ring;
};
template <class T>
T* room(std::vector<T>& a, std::size_t n) {
  if (a.size() < n) a.resize(n);
  return a.data();
}

// The label-setting order's progress and the sweeps' end, shared by the presolve's two threads.
class Pipeline {
 public:
  // The pass has set `done` positions.
  void publish(Index done) { at_.store(done, std::memory_order_release); }
  // It is done with n positions (−1: stopped, too low).
  void finish(Index n) {
    n_.store(n, std::memory_order_relaxed);
    done_.store(true, std::memory_order_release);
  }
  // Positions of the order there are so far (all of them once it is done; −1: stopped), and
  // whether it is done.
  [[nodiscard]] std::pair<Index, bool> order_so_far() const {
    if (done_.load(std::memory_order_acquire)) return {n_.load(std::memory_order_relaxed), true};
    return {at_.load(std::memory_order_acquire), false};
  }
  // Sweep s is the last (set before its end is published; the first such sweep stands).
  void stop_after(int s) {
    int was = last_.load(std::memory_order_relaxed);
    while (s < was && !last_.compare_exchange_weak(was, s, std::memory_order_release, std::memory_order_relaxed)) {
    }
  }
  [[nodiscard]] bool stopped_before(int s) const { return last_.load(std::memory_order_acquire) < s; }
  [[nodiscard]] int last() const { return last_.load(std::memory_order_acquire); }

 private:
  alignas(64) std::atomic<Index> at_{0};
  std::atomic<Index> n_{0};
  std::atomic<bool> done_{false};
  alignas(64) std::atomic<int> last_{std::numeric_limits<int>::max()};
};


}  // namespace

PresolveResult presolve_steady(const Shape& shape, std::span<const std::uint8_t> blocked, std::span<const Cell> targets,
                               const ModelParams& params, const Neighbourhood& nb, double tolerance, double min_activity,
                               const std::function<void(int, double)>& on_sweep, int threads) {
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
  thread_local Workspace ws;
  std::uint8_t* const free = room(ws.free, sz);  // inside and not blocked
  std::fill_n(free, sz, std::uint8_t{0});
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
  std::uint32_t* const legal = room(ws.legal, sz);
  std::fill_n(legal, sz, 0u);
  // Connection by connection, a row at a time (a vectorised AND of the end's and the between
  // cells' free bytes; cell by cell with a loop per connection this was most of the set-up).
  for (int k = 0; k < K; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    std::vector<Index> check{off[sk]};
    check.insert(check.end(), between.begin() + static_cast<std::ptrdiff_t>(between_at[sk]), between.begin() + static_cast<std::ptrdiff_t>(between_at[sk + 1]));
    for (int y = 0; y < n1; ++y) {
      const std::size_t row = static_cast<std::size_t>(at(0, y));
      std::uint32_t* lg = legal + row;
      const std::uint8_t* fr = free + row;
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
  std::uint8_t* const is_target = room(ws.is_target, sz);
  std::fill_n(is_target, sz, std::uint8_t{0});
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
  // neighbour (earlier) and, seen from that neighbour, for the new cell (later). "No ancestor"
  // (and a root's parent) is position Z = the padded map's size, past every real one: a sentinel
  // with fc = 1.
  //
  // Each position has K slots, one per legal connection, in the order the sweep sums them: from
  // the bottom its earlier neighbours (connection k ascending), then the later ones that are not
  // its descendants; from the top down its descendants (those two in the order they are set). A
  // sweep reads them in two counted loops; with a loop per class over the bits of a mask (k
  // ascending in each) the sweeps took 16–20 % longer.
  //
  // On two threads (`threads` ≥ 2) the same arithmetic in the same order, as a pipeline of
  // passes over the positions, each trailing the one before it (docs/performance.md "The
  // presolve on two threads"): the label-setting order (thread 0), the rest of the slots
  // (thread 1, beside it), then sweep 1, 2, … on whichever thread is free. A pass takes a
  // position once the one before it is past every neighbour of it, so each position reads
  // exactly the values it reads on one thread; a sweep begun before the one ahead of it has
  // decided to stop is undone. The landscape is the same bit for bit for any thread count.
  const auto Z = static_cast<Index>(sz);
  const auto Ks = static_cast<std::size_t>(K);
  const bool piped = threads >= 2 && tolerance < 1.0;
  // By slot: the neighbour's position, its ancestor's (Z for an earlier neighbour; not used for a
  // descendant), the connection.
  // Each is written before it is read (the counts say which are), so they are left uninitialised.
  // 16 bits, not 8: a store through a byte type may alias anything, and the pass reloaded around it.
  Index* const nq = room(ws.nq, sz * Ks);
  Index* const anc = room(ws.anc, sz * Ks);
  std::uint16_t* const ck = room(ws.ck, sz * Ks);
  // By position: the slots from the bottom (earlier and later neighbours) and from the top
  // (descendants), set when the cell is (so left uninitialised too); the cell; the parent's
  // position (Z: none, a target); the activity (and Z's, 0).
  std::uint16_t* const n_up = room(ws.n_up, sz);
  std::uint16_t* const n_below = room(ws.n_below, sz);
  Index* const order = room(ws.order, sz);
  Index* const self = room(ws.self, sz);
  double* const v = room(ws.v, sz + 1);
  v[sz] = 0.0;
  double* const lacc = room(ws.lacc, sz + 1);
  std::fill_n(lacc, sz + 1, 0.0);
  Index* const pos = room(ws.pos, sz);  // by cell: its position (−1: not set)
  std::fill_n(pos, sz, Index{-1});
  std::int32_t* const queued = room(ws.queued, sz);  // the bucket a cell waits in
  std::fill_n(queued, sz, std::int32_t{-1});
  Index n = 0;                               // positions set
  Pipeline pipe;

  // The rest of q's slots (inline on one thread): its set neighbours p, from q's slots (the
  // label-setting pass wrote them from the bottom, n_up[q] of them), learn of q: a descendant of p
  // or a later neighbour (with the nearest ancestor of q at or before p). On two threads it reads
  // only what the pass has finished with (a cache line both threads write travels between the
  // cores at every write: reading the cells' positions here, the pass ran at half its speed).
  const auto slots = [&](Index q) {
    const auto sq = static_cast<std::size_t>(q);
    const Index parent = self[sq] == Z ? -1 : self[sq];
    for (std::size_t e = sq * Ks, end = e + n_up[sq]; e < end; ++e) {
      const Index p = nq[e];
      const auto r = static_cast<std::uint16_t>(reverse[ck[e]]);
      const auto sp = static_cast<std::size_t>(p);
      const std::size_t pb = sp * Ks;
      Index b = parent;  // q's nearest ancestor at or before p
      while (b > p) b = self[static_cast<std::size_t>(b)] == Z ? -1 : self[static_cast<std::size_t>(b)];
      if (b == p) {  // a descendant of p: from the top down
        const std::size_t d = pb + Ks - 1 - n_below[sp]++;
        nq[d] = q, ck[d] = r;
      } else {  // a later neighbour of p, not its descendant: after the earlier ones
        const std::size_t d = pb + n_up[sp]++;
        nq[d] = q, anc[d] = b >= 0 ? b : Z, ck[d] = r;
      }
    }
  };

  // 2. The sweeps' update of position q with this sweep's factors (fc); mr: the sweep's largest
  // relative change so far.
  // (Captured by value, raw pointers and constants: by reference, a store to fc or v might
  // change A, B or E for all the compiler knows, and the sweeps took 15 % longer.)
  const auto update = [vp = v, nqp = nq, ancp = anc, ckp = ck, upp = n_up, belowp = n_below, selfp = self, wp = w.data(), Ks, Z, A, B,
                       E](std::size_t sq, double* fc, double mr) {
    const std::size_t base = sq * Ks;
    const double vs = vp[sq], vo = vs * fc[static_cast<std::size_t>(selfp[sq])];
    double ln = 0, cc = 0;
    // The earlier neighbours, then the later ones (an earlier one's ancestor is the sentinel,
    // fc = 1: the same sum bit for bit as a loop of its own, one loop fewer).
    const std::size_t e2 = base + upp[sq];
    for (std::size_t e = base; e < e2; ++e) ln += wp[ckp[e]] * vp[static_cast<std::size_t>(nqp[e])] * fc[static_cast<std::size_t>(ancp[e])];
    for (std::size_t e = base + Ks - belowp[sq]; e < base + Ks; ++e) cc += wp[ckp[e]] * vp[static_cast<std::size_t>(nqp[e])];
    const double ip = selfp[sq] == Z ? E : 0.0, kk = A + ip + ln;  // a root is a target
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
    vp[sq] = xn;
    return mr;
  };
  // By position: new / old in this sweep (one thread). In lacc's memory once the label-setting
  // pass is done with it.
  double* const fc1 = lacc;
  double max_change = 1.0;
  const auto serial_sweeps = [&] {
    while (max_change > tolerance && out.sweeps < kMaxSweeps) {
      ++out.sweeps;
      double mr = 0;
      for (Index q = 0; q < n; ++q) mr = update(static_cast<std::size_t>(q), fc1, mr);
      max_change = mr;
      if (on_sweep) on_sweep(out.sweeps, max_change);
    }
  };

  // Two threads. Sweep s takes positions [c0, c1) once sweep s − 1 is past every neighbour of
  // them (past far[c1 − 1]), sweep 1 once their slots are complete; sweep s runs on one thread
  // when the sweep before it changed a value by more than the tolerance, here it may begin
  // before that is known (then it is undone). Up to kRing sweeps are under way at once, each
  // owned by the thread that began it, with its own factors and the values it replaced (`old`),
  // in lane s % kRing; a lane's progress is (sweep << 32) | positions done.
  // Eight lanes (16 bytes a cell each: 8.6 MB on Boston_2_256), fewer on a map so large that they
  // would take more than 64 MiB. Any number gives the same result; on Boston eight took
  // 1.42–1.46 × less time than one thread, four 1.37–1.40 ×, sixteen 1.31 × (a chain of sweeps
  // each waiting for the one ahead of it).
  const int kRing = static_cast<int>(std::clamp<std::size_t>((std::size_t{64} << 20) / (16 * sz + 16), 2, 8));
  constexpr Index kChunk = 64;
  struct alignas(64) Lane {
    std::atomic<std::uint64_t> at{0};  // (sweep << 32) | positions done
    std::atomic<bool> busy{false};     // a thread is advancing it (then it alone reads what follows)
    double *fc, *old;
    double mr;
  };
  // Allocated here, on the calling thread: memory a worker thread allocates comes from its own
  // arena, which glibc gives back to the system on free (each plan then faulted its pages in
  // again, ~1,200 faults on Boston); untouched lanes cost no memory.
  const std::unique_ptr<Lane[]> lanes(piped ? new Lane[kRing] : nullptr);
  double* const lane_mem = piped ? room(ws.lane_mem, static_cast<std::size_t>(kRing) * (2 * sz + 1)) : nullptr;
  for (int r = 0; piped && r < kRing; ++r) {
    lanes[r].fc = lane_mem + static_cast<std::size_t>(r) * (2 * sz + 1);
    lanes[r].old = lanes[r].fc + sz + 1;
  }
  const auto tick = [](int sweep, Index done) { return (static_cast<std::uint64_t>(sweep) << 32) | static_cast<std::uint32_t>(done); };
  // By position, from the slots' pass (two threads): its set neighbours so far, the last of them,
  // and the farthest position any neighbour of it or of a position before it has (final once
  // `complete` is past).
  std::uint16_t* const seen = piped ? room(ws.seen, sz) : nullptr;
  Index* const last_nb = piped ? room(ws.last_nb, sz) : nullptr;
  Index* const far = piped ? room(ws.far, sz) : nullptr;
  struct alignas(64) Shared {
    std::atomic<Index> complete{0};  // positions whose slots are all written (thread 1)
    std::atomic<int> next{1};        // the next sweep to begin
  };
  Shared sh;
  std::array<double, kMaxSweeps + 1> change_of{};
  std::exception_ptr failed;  // the first exception from on_sweep (calls come one at a time, in order)
  // The order's length once the label-setting pass is done (n, which that thread alone reads
  // while it grows); until then more than any position.
  const auto order_length = [&] {
    const auto [have, done] = pipe.order_so_far();
    return done ? have : std::numeric_limits<Index>::max() - kChunk;
  };
  // Whether sweep s may take the positions up to c1.
  const auto may = [&](int s, Index c1) {
    if (s == 1) return sh.complete.load(std::memory_order_acquire) >= c1;
    const std::uint64_t before = lanes[(s - 1) % kRing].at.load(std::memory_order_acquire);
    if (before < tick(s - 1, c1)) return false;  // then far[c1 − 1] is final
    return before >= tick(s - 1, far[static_cast<std::size_t>(c1 - 1)] + 1);
  };
  // Sweep s (in `lane`, held) as far as it may go.
  const auto advance = [&](int s, Lane& lane, bool& did) {
    Index c = static_cast<Index>(lane.at.load(std::memory_order_relaxed) & 0xffffffffu);
    double mr = lane.mr;
    double* const fc = lane.fc;
    double* const old = lane.old;
    const Index nt = order_length();
    while (c < nt) {
      const Index c1 = std::min(c + kChunk, nt);
      // In this order: a sweep publishes its end after deciding whether it is the last, so once
      // the one before is seen far enough, so is its decision.
      if (!may(s, c1) || pipe.stopped_before(s)) return void(lane.mr = mr);
      for (Index q = c; q < c1; ++q) {
        const auto sq = static_cast<std::size_t>(q);
        old[sq] = v[sq];
        mr = update(sq, fc, mr);
      }
      c = c1;
      did = true;
      if (c1 < nt) lane.at.store(tick(s, c1), std::memory_order_release);
    }
    change_of[static_cast<std::size_t>(s)] = lane.mr = mr;
    const bool last = !(mr > tolerance) || s == kMaxSweeps;
    if (last) pipe.stop_after(s);
    if (on_sweep) {  // before the sweep behind it may finish: in order
      try {
        on_sweep(s, mr);
      } catch (...) {  // out of presolve_steady() once both threads are done, not through OpenMP
        if (!failed) failed = std::current_exception();
      }
    }
    lane.at.store(tick(s, nt), std::memory_order_release);
  };
  // Begins the next sweep if its lane is free and the sweep before it has begun.
  const auto begin = [&] {
    int s = sh.next.load(std::memory_order_acquire);
    if (s > kMaxSweeps || pipe.stopped_before(s)) return false;
    Lane& lane = lanes[s % kRing];
    if (s > 1 && lanes[(s - 1) % kRing].at.load(std::memory_order_acquire) < tick(s - 1, 0)) return false;
    if (s > kRing && lane.at.load(std::memory_order_acquire) < tick(s - kRing, order_length())) return false;
    if (!sh.next.compare_exchange_strong(s, s + 1, std::memory_order_acq_rel)) return false;
    lane.fc[sz] = 1.0;
    lane.mr = 0.0;
    lane.at.store(tick(s, 0), std::memory_order_release);
    return true;
  };
  // Thread 1, beside the label-setting pass: the slots, and which positions are complete.
  Index slotted = 0, done_to = 0, far_run = 0;
  const auto advance_slots = [&](bool& did) {
    const auto [have, order_done] = pipe.order_so_far();
    if (have < 0) return false;  // stopped: too low
    // Two chunks behind the order while it grows: the slots of the positions the pass is setting
    // share cache lines with theirs (n_up, the slots from the bottom).
    for (const Index upto = order_done ? have : have - 2 * kChunk; slotted < upto; ++slotted) {
      const Index q = slotted;
      const auto sq = static_cast<std::size_t>(q);
      slots(q);
      seen[sq] = n_up[sq];
      last_nb[sq] = q;
      for (std::size_t e = sq * Ks, end = e + n_up[sq]; e < end; ++e) {
        const auto sp = static_cast<std::size_t>(nq[e]);
        ++seen[sp];
        last_nb[sp] = q;
      }
      did = true;
    }
    const bool all = order_done && slotted == have;

    Index to = done_to;
    for (; to < slotted; ++to) {
      const auto st = static_cast<std::size_t>(to);
      if (!all && seen[st] != std::popcount(legal[static_cast<std::size_t>(order[st])])) break;
      far[st] = far_run = std::max(far_run, last_nb[st]);
    }
    if (to != done_to) sh.complete.store(done_to = to, std::memory_order_release);
    return !all;
  };
  // A thread's loop: the slots (thread 1), then every sweep under way, oldest first, that no
  // other thread is advancing, then a new one; until the last sweep is done.
  const auto work = [&](bool with_slots) {
    bool slots_left = with_slots;
    for (int idle = 0;;) {
      bool did = false;
      if (slots_left) {
        slots_left = advance_slots(did);
        if (pipe.order_so_far().first < 0) return;
      }
      const int next = sh.next.load(std::memory_order_acquire);
      for (int s = std::max(1, next - kRing); s < next; ++s) {
        Lane& lane = lanes[s % kRing];
        const std::uint64_t a = lane.at.load(std::memory_order_acquire);
        if (static_cast<int>(a >> 32) != s || static_cast<Index>(a & 0xffffffffu) >= order_length()) continue;
        if (lane.busy.exchange(true, std::memory_order_acquire)) continue;
        const std::uint64_t held = lane.at.load(std::memory_order_relaxed);  // still s, not done?
        if (static_cast<int>(held >> 32) == s && static_cast<Index>(held & 0xffffffffu) < order_length()) advance(s, lane, did);
        lane.busy.store(false, std::memory_order_release);
      }
      if (pipe.stopped_before(std::numeric_limits<int>::max())) return;  // the last sweep is done
      if (begin()) did = true;
      if (did) {
        idle = 0;
      } else if (++idle < 4096) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
  };

  bool too_low = false, piped_run = false;
  {
    // Keyed by lacc, not by the tentative value B·lacc/(A + lacc): the same order (it rises with
    // lacc), without a division per update. A cell's key is at most kWindow − 1 buckets below
    // the one being emptied (a neighbour gets at least w_min·ξ from it), so kWindow buckets in a
    // ring hold them all.
    constexpr std::int32_t kWindow = 64;
    const std::uint32_t top_key = key_of(wsum * B);
    std::vector<std::vector<Index>>& ring = ws.ring;  // (a pass stopped early left some full)
    ring.resize(kWindow);
    for (auto& bucket : ring) bucket.clear();
    std::int32_t top = 0, last = 0;
    const auto push = [&](Index c, std::int32_t b) {
      ring[static_cast<std::size_t>(b % kWindow)].push_back(c);
      queued[static_cast<std::size_t>(c)] = b;
      last = std::max(last, b);
    };
    const double c_est = (B / A) * (1.0 + kLookahead);
    const auto set = [&](Index i) {
      const auto si = static_cast<std::size_t>(i);
      const Index q = n;  // its position
      const auto sq = static_cast<std::size_t>(q);
      const double ip = is_target[si] ? E : 0.0, ln = lacc[si];
      double al = 0, cc = 0, best = 0;
      Index bp = -1;
      const std::uint32_t lm = legal[si];
      std::uint32_t setm = 0;
      std::uint16_t nl = 0;  // q's earlier neighbours: its slots from the bottom, k ascending
      for (std::uint32_t m = lm; m; m &= m - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        const auto sj = static_cast<std::size_t>(i + off[k]);
        const Index p = pos[sj];
        if (p >= 0) {
          setm |= 1u << k;
          const double t = w[k] * v[static_cast<std::size_t>(p)];
          if (t > best) best = t, bp = p;
          const std::size_t e = sq * Ks + nl++;
          nq[e] = p, anc[e] = Z, ck[e] = static_cast<std::uint16_t>(k);  // no ancestor: fc = 1
        } else {
          al += w[k] * lacc[sj];
          cc += w[k] * w[k];
        }
      }
      al *= c_est, cc *= c_est;
      const double kk = A + ip + ln;
      // eq. (2.7) at rest, ξ_i(A + [I]^+ + L) = B([I]^+ + L), with L = ln + al + cc·ξ_i.
      const double x = B * cc < kImplicitBelow * kk ? B * (ip + ln + al) / (kk + al - B * cc) : B * (ip + ln) / kk;
      n = q + 1;
      order[sq] = i;
      pos[si] = q;
      v[sq] = x;
      self[sq] = is_target[si] || bp < 0 ? Z : bp;
      n_up[sq] = nl, n_below[sq] = 0;  // the later neighbours' slots follow the earlier ones
      if (!piped) slots(q);
      else if ((q & 63) == 63) pipe.publish(q + 1);
      for (std::uint32_t m = lm & ~setm; m; m &= m - 1) {  // not set yet: its input grows
        const auto k = static_cast<std::size_t>(std::countr_zero(m));
        const Index j = i + off[k];
        const auto sj = static_cast<std::size_t>(j);
        lacc[sj] += w[k] * x;
        const std::uint32_t kj = key_of(lacc[sj]);
        const std::int32_t b = std::clamp(kj >= top_key ? 0 : static_cast<std::int32_t>(top_key - kj), top, top + kWindow - 1);
        if (queued[sj] != b) push(j, b);
      }
      return x;
    };
    const auto label = [&] {
      for (const auto& t : targets) push(at(t[0], t[1]), 0);
      // The values fall in this order: once one is below min_activity the far field would be
      // needed, and the pass stops there instead of setting the rest of a large map.
      for (top = 0; top <= last && !too_low; ++top) {
        auto& bucket = ring[static_cast<std::size_t>(top % kWindow)];
        for (std::size_t h = 0; h < bucket.size() && !too_low; ++h) {  // grows while emptied: first in, first out
          const Index c = bucket[h];
          if (pos[static_cast<std::size_t>(c)] < 0 && queued[static_cast<std::size_t>(c)] == top) too_low = set(c) < min_activity;
        }
        bucket.clear();
      }
    };
    fc1[Z] = 1.0;  // (the pass never touches lacc's last entry)
    if (!piped) {
      label();
      if (!too_low) serial_sweeps();
    } else {
#pragma omp parallel num_threads(2)
      {
        if (omp_get_num_threads() != 2) {  // one thread after all (a nested region): in turn
          label();
          if (!too_low) {
            for (Index q = 0; q < n; ++q) slots(q);
            serial_sweeps();
          }
        } else if (omp_get_thread_num() == 0) {
          piped_run = true;
          label();
          pipe.finish(too_low ? -1 : n);
          if (!too_low) work(false);
        } else {
          work(true);
        }
      }
    }
    if (too_low) return out.why_not = "the landscape reaches below min_activity (where the far field takes over: docs/numerics.md)", out;
  }
  if (failed) std::rethrow_exception(failed);
  if (piped_run) {
    out.sweeps = pipe.last(), max_change = change_of[static_cast<std::size_t>(out.sweeps)];
    // A sweep begun after the last: its values back (one after it took no position it did not).
    const Lane& after = lanes[(out.sweeps + 1) % kRing];
    const std::uint64_t got = after.at.load(std::memory_order_acquire);
    if (static_cast<int>(got >> 32) == out.sweeps + 1) std::copy(after.old, after.old + (got & 0xffffffffu), v);
  }
  out.max_change = max_change;
  std::fill_n(lacc, sz + 1, 0.0);  // the activity by cell, in lacc's memory again
  const double* const gv = lacc;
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

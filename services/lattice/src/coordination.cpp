#include "binn/lattice/coordination.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

namespace binn::lattice::coord {

Motion motion_of(const Agent& a, const Vec2& p) {
  const double dx = p.x - a.at.x, dy = p.y - a.at.y, d = std::hypot(dx, dy);
  const double cheb = std::max(std::abs(dx), std::abs(dy));
  return {a.at, p, a.grid_speed && cheb > 1e-12 ? a.speed * d / cheb : a.speed};
}

namespace {

struct Leg {  // position(t) = p + v t on [0, T] (T = inf: for ever)
  Vec2 p, v;
};

double duration(const Motion& m) {
  const double d = std::hypot(m.to.x - m.from.x, m.to.y - m.from.y);
  return d < 1e-12 ? 0.0 : d / m.speed;
}

Vec2 at(const Motion& m, double t) {
  const double T = duration(m);
  if (T <= 0 || t >= T) return m.to;
  const double s = t / T;
  return {m.from.x + s * (m.to.x - m.from.x), m.from.y + s * (m.to.y - m.from.y)};
}

Vec2 velocity(const Motion& m, double t) {
  const double T = duration(m);
  if (T <= 0 || t >= T) return {0, 0};
  return {(m.to.x - m.from.x) / T, (m.to.y - m.from.y) / T};
}

// Least |r0 + w t| over t in [0, len].
double least_on(const Vec2& r0, const Vec2& w, double len) {
  const double ww = w.x * w.x + w.y * w.y;
  double t = ww < 1e-18 ? 0.0 : -(r0.x * w.x + r0.y * w.y) / ww;
  t = std::clamp(t, 0.0, len);
  return std::hypot(r0.x + w.x * t, r0.y + w.y * t);
}

}  // namespace

double least_distance(const Motion& m1, const Motion& m2) {
  // The relative position is piecewise linear, with breaks where either motion ends.
  const double t1 = duration(m1), t2 = duration(m2);
  const double breaks[3] = {0.0, std::min(t1, t2), std::max(t1, t2)};
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    const double a = breaks[k], b = breaks[k + 1];
    const Vec2 p1 = at(m1, a), p2 = at(m2, a), v1 = velocity(m1, a), v2 = velocity(m2, a);
    best = std::min(best, least_on({p1.x - p2.x, p1.y - p2.y}, {v1.x - v2.x, v1.y - v2.y}, b - a));
  }
  const Vec2 e1 = at(m1, breaks[2]), e2 = at(m2, breaks[2]);  // both holding for ever after
  return std::min(best, std::hypot(e1.x - e2.x, e1.y - e2.y));
}

namespace {

class Pibt {
 public:
  Pibt(const std::vector<Agent>& agents, double margin) : a_(agents), margin_(margin) {
    const std::size_t n = a_.size();
    motion_.resize(n);
    decided_.assign(n, false);
    on_stack_.assign(n, false);
    pushed_.assign(n, false);
    stay_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      stay_[i] = {a_[i].at, a_[i].at, 1.0};
      if (!a_[i].at_rest) {  // in transit: fixed
        motion_[i] = motion_of(a_[i], a_[i].to);
        decided_[i] = true;
      }
    }
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::stable_sort(order_.begin(), order_.end(), [&](std::size_t x, std::size_t y) { return a_[x].priority > a_[y].priority; });
  }

  Decision run() {
    for (const std::size_t i : order_)
      if (!decided_[i]) solve(i);
    Decision d;
    d.vetoed = safety_pass();
    for (std::size_t i = 0; i < a_.size(); ++i) d.next.push_back(motion_[i].to);
    d.pushed = pushed_;
    return d;
  }

 private:
  bool clash(std::size_t i, const Motion& mi, std::size_t j, const Motion& mj) const {
    return least_distance(mi, mj) < a_[i].radius + a_[j].radius + margin_;
  }

  // Whether motion m of agent i conflicts with what is decided: the decided agents' motions, and
  // for those still deciding up the recursion also their staying (they may yet fall back to it).
  bool conflicts_with_decided(std::size_t i, const Motion& m) const {
    for (std::size_t j = 0; j < a_.size(); ++j) {
      if (j == i || !decided_[j]) continue;
      if (clash(i, m, j, motion_[j])) return true;
      if (on_stack_[j] && clash(i, m, j, stay_[j])) return true;
    }
    return false;
  }

  static bool same(const Vec2& p, const Vec2& q) { return std::abs(p.x - q.x) < 1e-9 && std::abs(p.y - q.y) < 1e-9; }
  bool pocket(std::size_t i, std::size_t c) const { return c < a_[i].pocket.size() && a_[i].pocket[c]; }
  // Whether p is another agent's goal: 0 no, 1 yes, 2 the goal of an agent pushing i (on the stack).
  int goal_at(std::size_t i, const Vec2& p) const {
    int found = 0;
    for (std::size_t j = 0; j < a_.size(); ++j)
      if (j != i && a_[j].goal && same(*a_[j].goal, p)) found = std::max(found, on_stack_[j] ? 2 : 1);
    return found;
  }

  // Agent i's candidates in the order it tries them. Pushed by a motion in direction `push`,
  // the moves that do not improve on staying (those after staying in its own order) go aside
  // of the pusher's way before along it: a robot parked in a corridor with a niche steps into
  // the niche instead of being driven ahead of the pusher to the corridor's end. Moves onto
  // another robot's goal come after those, then moves into a goal pocket (a robot pushed into
  // another's pocket blocks it: the pocket's robot would have to swap with it in a dead end),
  // and moves onto the goal of a robot pushing it (up the recursion) last of all: pushed off
  // its own goal onto its pusher's, it is pushed on when the pusher arrives, rises to the top
  // priority, pushes the pusher back off its goal, and the two trade goals for ever (seen on
  // random-32-32-20 at k = 64).
  std::vector<Vec2> order_of(std::size_t i, const Vec2* push) const {
    const auto& c = a_[i].candidates;
    if (!push) return c;
    const auto stay = std::find_if(c.begin(), c.end(), [&](const Vec2& v) { return v.x == a_[i].at.x && v.y == a_[i].at.y; });
    if (stay == c.end()) return c;
    // Groups after the improving moves and staying: [class][along], class 0 free, 1 another's
    // goal, 2 a pocket, 3 a pusher's goal.
    std::vector<Vec2> out(c.begin(), stay + 1), group[4][2];
    const double n = std::hypot(push->x, push->y);
    for (auto it = stay + 1; it != c.end(); ++it) {
      const auto k = static_cast<std::size_t>(it - c.begin());
      const double dot = ((it->x - a_[i].at.x) * push->x + (it->y - a_[i].at.y) * push->y) / (n > 0 ? n : 1.0);
      const int goal = goal_at(i, *it);
      const int cls = goal == 2 ? 3 : pocket(i, k) ? 2 : goal == 1 ? 1 : 0;
      group[cls][dot > 1e-9 ? 1 : 0].push_back(*it);
    }
    for (auto& cls : group)
      for (auto& g : cls) out.insert(out.end(), g.begin(), g.end());
    return out;
  }

  // PIBT's swap (decide()): the agent i must pull out of a dead end, or none.
  std::optional<std::size_t> swap_partner(std::size_t i) const {
    const auto& c = a_[i].candidates;
    if (c.empty() || same(c[0], a_[i].at)) return std::nullopt;
    for (std::size_t j = 0; j < a_.size(); ++j) {
      if (j == i || !a_[j].at_rest || decided_[j] || on_stack_[j] || !same(a_[j].at, c[0])) continue;
      const auto& cj = a_[j].candidates;
      if (cj.empty() || !same(cj[0], a_[i].at)) return std::nullopt;
      for (std::size_t k = 0; k < cj.size(); ++k)
        if (!same(cj[k], a_[j].at) && !same(cj[k], a_[i].at) && !pocket(j, k)) return std::nullopt;  // it can give way
      return j;
    }
    return std::nullopt;
  }

  // Agent j follows into the cell agent i left, if that conflicts with nothing decided and
  // with no one standing still.
  void pull(std::size_t j, std::size_t i) {
    const Motion m = motion_of(a_[j], a_[i].at);
    if (conflicts_with_decided(j, m)) return;
    for (std::size_t k = 0; k < a_.size(); ++k)
      if (k != j && !decided_[k] && clash(j, m, k, stay_[k])) return;
    motion_[j] = m;
    decided_[j] = true;
    pushed_[j] = true;
  }

  // PIBT's recursive step for agent i (pushed by a motion in direction `push`, or not); true
  // when it got one of its candidates.
  bool solve(std::size_t i, const Vec2* push = nullptr) {
    on_stack_[i] = true;
    const auto partner = swap_partner(i);
    std::vector<Vec2> order = order_of(i, push);
    if (partner) order.assign(a_[i].candidates.rbegin(), a_[i].candidates.rend());
    for (const Vec2& c : order) {
      const Motion m = motion_of(a_[i], c);
      if (conflicts_with_decided(i, m)) continue;
      // The undecided agents in the way (where they stand) must make room: priority inheritance.
      std::vector<std::size_t> blockers;
      for (const std::size_t k : order_)
        if (k != i && !decided_[k] && !on_stack_[k] && clash(i, m, k, stay_[k])) blockers.push_back(k);
      motion_[i] = m;
      decided_[i] = true;
      bool ok = true;
      for (const std::size_t k : blockers) {
        if (decided_[k]) {  // decided meanwhile, inside another blocker's recursion
          if (clash(i, m, k, motion_[k])) ok = false;
        } else {
          pushed_[k] = true;
          const Vec2 dir{m.to.x - m.from.x, m.to.y - m.from.y};
          if (!solve(k, &dir) || clash(i, m, k, motion_[k])) ok = false;
        }
        if (!ok) break;
      }
      if (ok) {
        on_stack_[i] = false;
        if (partner && !decided_[*partner] && !same(c, a_[i].at)) pull(*partner, i);
        return true;
      }
      decided_[i] = false;  // backtrack: the next candidate
    }
    motion_[i] = stay_[i];
    decided_[i] = true;
    on_stack_[i] = false;
    return false;
  }

  // Every pair once more; a conflicting mover of lower priority stays instead (repeated until
  // none is left). The recursion above should leave nothing to do here.
  std::size_t safety_pass() {
    std::size_t vetoed = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t x = 0; x < order_.size() && !changed; ++x)
        for (std::size_t y = x + 1; y < order_.size() && !changed; ++y) {
          const std::size_t i = order_[x], j = order_[y];  // i has the higher priority
          if (!clash(i, motion_[i], j, motion_[j])) continue;
          for (const std::size_t k : {j, i}) {
            const bool moves = a_[k].at_rest && (motion_[k].to.x != a_[k].at.x || motion_[k].to.y != a_[k].at.y);
            if (!moves) continue;
            motion_[k] = stay_[k];
            ++vetoed;
            changed = true;
            break;
          }
        }
    }
    return vetoed;
  }

  const std::vector<Agent>& a_;
  double margin_;
  std::vector<Motion> motion_, stay_;
  std::vector<bool> decided_, on_stack_, pushed_;
  std::vector<std::size_t> order_;
};

}  // namespace

Decision decide(const std::vector<Agent>& agents, double margin) { return Pibt(agents, margin).run(); }

DeadEnds dead_ends(std::size_t n, const std::function<void(std::size_t, std::vector<std::size_t>&)>& neighbours,
                   const std::vector<std::size_t>& goals) {
  DeadEnds d;
  d.dead.assign(n, false);
  d.parent.assign(n, -1);
  d.holds_goal.assign(n, false);
  std::vector<std::vector<std::size_t>> adj(n);
  std::vector<std::size_t> degree(n), order, queue;
  for (std::size_t v = 0; v < n; ++v) {
    neighbours(v, adj[v]);
    degree[v] = adj[v].size();
    if (degree[v] <= 1) queue.push_back(v);
  }
  // Peel nodes of degree <= 1; a node's parent is its one neighbour left when it goes.
  while (!queue.empty()) {
    const std::size_t v = queue.back();
    queue.pop_back();
    if (d.dead[v]) continue;
    d.dead[v] = true;
    order.push_back(v);
    for (const std::size_t u : adj[v]) {
      if (d.dead[u]) continue;
      d.parent[v] = static_cast<std::int64_t>(u);
      if (--degree[u] == 1) queue.push_back(u);
    }
  }
  for (const std::size_t g : goals)
    if (g < n) d.holds_goal[g] = true;
  // Children go before their parents: a goal marks the way up to the 2-core.
  for (const std::size_t v : order)
    if (d.holds_goal[v] && d.parent[v] >= 0 && d.dead[static_cast<std::size_t>(d.parent[v])]) d.holds_goal[static_cast<std::size_t>(d.parent[v])] = true;
  return d;
}

}  // namespace binn::lattice::coord

#include "binn/lattice/planner.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

#include "binn/lattice/dijkstra.hpp"
#include "binn/lattice/error.hpp"
#include "binn/lattice/network.hpp"
#include "binn/lattice/presolve.hpp"
#include "binn/lattice/scene.hpp"

namespace binn::lattice {
namespace {

struct PrecisionName {
  Precision value;
  const char* name;
};
constexpr PrecisionName kPrecisions[] = {{Precision::Float, "float"}, {Precision::Double, "double"}};

std::string cell_text(const Shape& shape, const Cell& c) {
  std::ostringstream s;
  s << '(';
  for (int a = 0; a < shape.axes(); ++a) s << (a ? "," : "") << c[a];
  s << ')';
  return s.str();
}

// Why the landscape is zero at `at`: no way to the target at all, or how far from the target
// (along the lattice) the activity stays above zero against how far `at` is — the activity
// decays with every cell it spreads and, in float, underflows to 0 (docs/models.md).
template <class T>
std::string unreached(const Network<T>& net, const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& goal,
                      const Cell& at) {
  const auto dist = distances(shape, blocked, goal, net.neighbourhood());
  const Indexer ix(shape);
  const double here = dist[static_cast<std::size_t>(ix.index(at))];
  if (!std::isfinite(here)) return "activity is zero: no way along the lattice connects it with the target";
  double reach = 0;
  for (std::size_t i = 0; i < dist.size(); ++i)
    if (std::isfinite(dist[i]) && std::isfinite(net.log_activity(ix.cell(static_cast<std::int64_t>(i))))) reach = std::max(reach, dist[i]);
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "activity is zero: the landscape reaches " << reach << " cells from the target along the lattice, and this cell is "
    << here << " away; ";
  if (net.params().far_field) {  // no underflow: the wave has not got here (one cell per iteration)
    s << "settling stopped before the activity spread this far (--max-iterations)";
    return s.str();
  }
  s << "the activity underflows in between";
  if constexpr (std::is_same_v<T, float>) s << " (in float: --precision double reaches further)";
  else s << " (a model that decays less per cell reaches further: docs/models.md)";
  s << "; the far field (the default, docs/numerics.md) reaches at any distance";
  return s.str();
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The presolve's and the clearance's threads: two where two were asked for, this process may run
// on two cores and (the adaptive policy) no other work keeps the second one busy; the presolve's
// two threads wait for each other spinning, as a step's do (docs/performance.md "The presolve on
// two threads").
int helper_threads(const PlanOptions& opt) {
  const int cores = usable_cores();
  if (opt.threads < 2 || cores < 2) return 1;
  if (opt.thread_policy != NetworkThreadPolicy::Adaptive) return 2;
  const int others = busy_other_cores();
  return others < 0 || cores - others >= 2 ? 2 : 1;
}

template <class T>
PlanResult plan_with(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                     const Cell& goal, const PlanOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  Network<T> net = opt.car ? Network<T>(shape, opt.model, Neighbourhood::car(shape, *opt.car))
                          : Network<T>(shape, opt.model, opt.neighbourhood);
  net.set_threads(opt.threads, opt.thread_policy);
  net.set_obstacles(blocked);
  net.set_target(goal, true);
  PlanResult r;
  const int helpers = helper_threads(opt);  // the presolve's and the clearance's
  if (opt.presolve && std::is_same_v<T, double> && !opt.car) {
    // To a quarter of the tolerance: about 3e-7 of each cell's activity from the fixed point,
    // closer than Jacobi's own stop (~5e-6 on Boston), so that near-ties are decided as the fixed
    // point decides them. At four times the tolerance (one sweep fewer: the confirming iteration
    // already finds nothing above it) one row of the shipped .scen files (maze-32-32-2 row 56, of
    // 2,164) took the other of two near-equal neighbours. The Jacobi iterations that follow decide
    // when it is settled, as from rest.
    const Cell targets[] = {goal};
    const PresolveResult pre = presolve_steady(shape, blocked, targets, opt.model, net.neighbourhood(), opt.tolerance / 4, 1e-250,
                                               opt.on_presolve_sweep, helpers);
    if (pre.used) {
      net.set_activity(pre.activity);
      r.presolve_sweeps = pre.sweeps;
    }
  }
  int cap = opt.max_iterations;
  if (cap == 0) {
    cap = 100;
    for (int a = 0; a < shape.axes(); ++a) cap += 20 * shape.size(a);
  }
  while (r.iterations < cap) {
    ++r.iterations;
    const std::size_t changing = net.step(kSteadyStep, opt.tolerance);
    if (opt.on_iteration) opt.on_iteration(r.iterations, cap, changing);
    if (changing == 0) {
      r.settled = true;
      break;
    }
  }
  r.settle_ms = ms_since(t0);
  r.start_activity = static_cast<double>(net.activity(start));
  r.start_log_activity = net.log_activity(start);
  Cell at = start;
  r.path.push_back(at);
  const std::size_t max_steps = shape.cells();
  while (at != goal && r.path.size() <= max_steps) {
    const Move m = net.next_move(at);  // eq. (2.8)
    if (m.stay()) break;
    r.length += net.neighbourhood().offsets(at[2])[m.offset].distance;
    at = m.to;
    r.path.push_back(at);
  }
  r.steps = static_cast<int>(r.path.size()) - 1;
  r.reached = at == goal;
  if (r.reached)
    r.outcome = "reached";
  else if (r.path.size() > max_steps)
    r.outcome = "step limit at " + cell_text(shape, at);
  else
    r.outcome = "stalled at " + cell_text(shape, at) +
                (net.activity(at) != T(0) || std::isfinite(net.log_activity(at)) ? " (no better legal neighbour)"
                                                                                   : " (" + unreached(net, shape, blocked, goal, at) + ")");
  r.min_clearance = std::numeric_limits<double>::infinity();
  if (!r.path.empty()) {
    const auto dist = clearances(shape, blocked, helpers);  // linear in the map (clearance() per cell was cubic on open maps)
    const Indexer ix(shape);
    double sum = 0;
    for (const auto& c : r.path) {
      const double d = dist[static_cast<std::size_t>(ix.index(c))];
      r.min_clearance = std::min(r.min_clearance, d);
      sum += d;
    }
    r.mean_clearance = sum / static_cast<double>(r.path.size());
  }
  r.plan_ms = ms_since(t0);  // the whole time, clearance included
  return r;
}

}  // namespace

const char* to_string(Precision p) {
  for (const auto& e : kPrecisions)
    if (e.value == p) return e.name;
  return "?";
}

Precision precision_from_string(const std::string& s) {
  for (const auto& e : kPrecisions)
    if (s == e.name) return e.value;
  throw ParameterError("precision = '" + s + "': must be one of float, double");
}

void PlanOptions::validate() const {
  model.validate();
  neighbourhood.validate();
  if (!(tolerance > 0.0 && tolerance < 1.0))
    throw ParameterError("plan.tolerance = " + std::to_string(tolerance) + ": must be in (0, 1)");
  if (max_iterations < 0)
    throw ParameterError("plan.max_iterations = " + std::to_string(max_iterations) + ": must be >= 0");
  if (threads < 1 || threads > 1024)
    throw ParameterError("plan.threads = " + std::to_string(threads) + ": must be in [1, 1024]");
}

PlanResult plan(const Shape& shape, std::span<const std::uint8_t> blocked, const Cell& start,
                const Cell& goal, const PlanOptions& options) {
  options.validate();
  const Indexer ix(shape);
  if (blocked.size() != ix.total())
    throw ParameterError("plan: occupancy has " + std::to_string(blocked.size()) + " cells, lattice has " +
                         std::to_string(ix.total()));
  for (const auto& [name, c] : {std::pair{"start", start}, std::pair{"goal", goal}}) {
    if (!shape.contains(c))
      throw ParameterError(std::string(name) + " " + cell_text(shape, c) + " is outside the " +
                           shape.describe() + " lattice");
    if (blocked[ix.index(c)]) throw ParameterError(std::string(name) + " " + cell_text(shape, c) + " is blocked");
  }
  return options.precision == Precision::Float ? plan_with<float>(shape, blocked, start, goal, options)
                                               : plan_with<double>(shape, blocked, start, goal, options);
}

}  // namespace binn::lattice

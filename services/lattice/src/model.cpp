#include "binn/lattice/model.hpp"

#include <array>
#include <cmath>
#include <cstdio>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {

constexpr std::array<ModelInfo, 11> kModels{{
    {Model::Shunting, "shunting", "(2.7)", "shunting, excitatory lateral connections (the thesis' model)"},
    {Model::ShuntingInhibitory, "shunting-inhibitory", "(2.17)",
     "shunting, inhibitory lateral connections; target at the valley, descent (2.18)"},
    {Model::Additive, "additive", "(2.23)", "additive, excitatory lateral connections"},
    {Model::AdditiveInhibitory, "additive-inhibitory", "(2.28)",
     "additive, inhibitory lateral connections; descent (2.18)"},
    {Model::Safety, "safety", "(3.4)", "shunting with thresholded inhibitory connections (beta, sigma): clearance"},
    {Model::SafetyAdditive, "safety-additive", "(3.11)/(3.12)", "additive with thresholded inhibitory connections"},
    {Model::Glasius, "glasius", "(2.33)/(2.35)", "Glasius et al.'s Hopfield-type network (baseline, gamma)"},
    {Model::MaxLateral, "max-lateral", "docs/models.md",
     "lateral max instead of sum (lambda): static paths shortest on the move graph"},
    {Model::GlasiusContinuous, "glasius-continuous", "docs/models.md",
     "Glasius et al.'s network with a continuous g (gamma*a up to 1/gamma): plans static maps"},
    {Model::ShuntingClearance, "shunting-clearance", "docs/models.md",
     "the shunting landscape; each move the higher neighbour that keeps most clear (clearance_weight, clearance_cap): reaches wherever shunting does"},
    {Model::ShuntingMargin, "shunting-margin", "docs/models.md",
     "shunting whose cells near obstacles are inhibited in proportion to their excitation (margin, clearance_cap): reaches wherever shunting does, swings wide"},
}};

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
void in_range(const char* field, double v, double lo, double hi, bool lo_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw ParameterError(std::string("model.") + field + " = " + num(v) + ": must be in " + (lo_open ? "(" : "[") +
                         num(lo) + ", " + num(hi) + "]");
}

}  // namespace

std::span<const ModelInfo> models() { return kModels; }

const char* to_string(Model m) { return kModels[static_cast<std::size_t>(m)].name; }

Model model_from_string(const std::string& name) {
  std::string all;
  for (const auto& i : kModels) {
    if (name == i.name) return i.model;
    all += all.empty() ? "" : ", ";
    all += i.name;
  }
  throw ParameterError("model '" + name + "': unknown; expected one of " + all);
}

bool descends(Model m) { return m == Model::ShuntingInhibitory || m == Model::AdditiveInhibitory; }

bool bounded(Model m) {
  return m == Model::Shunting || m == Model::ShuntingInhibitory || m == Model::Safety || m == Model::MaxLateral ||
         m == Model::ShuntingClearance || m == Model::ShuntingMargin;
}

void ModelParams::validate() const {
  in_range("A", A, 0, 1e6, true);
  in_range("B", B, 0, 1e6, true);
  in_range("D", D, 0, 1e6, true);
  in_range("E", E, 0, 1e9, true);
  in_range("mu", mu, 0, 1e6, true);
  if (model == Model::Safety || model == Model::SafetyAdditive) {
    in_range("beta", beta, 0, 1, false);
    in_range("sigma", sigma, -10, 0, false);
  }
  if (model == Model::Glasius || model == Model::GlasiusContinuous) in_range("gamma", gamma, 0, 1, true);
  if (model == Model::ShuntingClearance) in_range("clearance_weight", clearance_weight, 0, 100, false);
  if (model == Model::ShuntingClearance || model == Model::ShuntingMargin)
    in_range("clearance_cap", clearance_cap, 1, 1000, false);
  if (model == Model::ShuntingMargin) in_range("margin", margin, 0, 0.99, false);  // b stays > 0: never a wall
  if (model == Model::MaxLateral) {
    in_range("lambda", lambda, 0, 10, true);
    // An obstacle must stay negative against the largest lateral input (B): A·B < D·E.
    if (!(A * B < D * E))
      throw ParameterError("model: max-lateral needs A*B < D*E so obstacles stay below zero (A*B = " + num(A * B) +
                           ", D*E = " + num(D * E) + ")");
  }
}

double ModelParams::gain(double inverse_distance_sum, std::size_t neighbours, double min_distance) const {
  switch (model) {
    case Model::Shunting:
    case Model::ShuntingClearance:
    case Model::ShuntingMargin:  // its inhibition only lowers the excitation's gain
    case Model::Safety: return B * mu * inverse_distance_sum / A;
    case Model::ShuntingInhibitory: return D * mu * inverse_distance_sum / A;
    case Model::Additive:
    case Model::AdditiveInhibitory:
    case Model::SafetyAdditive: return mu * inverse_distance_sum / A;
    case Model::Glasius:
    case Model::GlasiusContinuous: return gamma * mu * static_cast<double>(neighbours);
    case Model::MaxLateral: return std::exp(-lambda * min_distance);
  }
  return 0.0;
}

void ModelParams::validate_gain(double inverse_distance_sum, std::size_t neighbours, double min_distance) const {
  validate();
  const double g = gain(inverse_distance_sum, neighbours, min_distance);
  if (g < 1.0 || allow_supercritical) return;
  std::string what;
  switch (model) {
    case Model::Shunting:
    case Model::ShuntingClearance:
    case Model::ShuntingMargin:
    case Model::Safety:
      what = "B*mu*sum(1/d)/A; use A > " + num(B * mu * inverse_distance_sum) + " or a smaller mu";
      break;
    case Model::ShuntingInhibitory:
      what = "D*mu*sum(1/d)/A; use A > " + num(D * mu * inverse_distance_sum) + " or a smaller mu";
      break;
    case Model::Glasius:
    case Model::GlasiusContinuous: what = "gamma*mu*k; use gamma < " + num(1.0 / (mu * static_cast<double>(neighbours))); break;
    default: what = "mu*sum(1/d)/A; use A > " + num(mu * inverse_distance_sum) + " or a smaller mu"; break;
  }
  throw ParameterError(std::string(to_string(model)) + ": gain " + num(g) + " >= 1 with " +
                       std::to_string(neighbours) + " neighbours (A = " + num(A) + ", B = " + num(B) +
                       ", mu = " + num(mu) + "): the activity saturates to a plateau; gain = " + what +
                       ", or allow super-critical gain explicitly");
}

double connection_weight(const ModelParams& p, double d) {
  switch (p.model) {
    case Model::Glasius:
    case Model::GlasiusContinuous: return p.mu;
    case Model::MaxLateral: return std::exp(-p.lambda * d);
    default: return p.mu / d;  // eq. (2.6)
  }
}

}  // namespace binn::lattice

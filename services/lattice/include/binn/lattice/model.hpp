#pragma once
/// The neural models of thesis ch. 2–3 behind one parameter set, selectable by name.
///
/// Every model is linear in its own activity ξ_i for frozen neighbour signals,
///   dξ_i/dt = −a_i ξ_i + b_i,
/// with a_i > 0 and b_i functions of the external input and the lateral sums; that is what the
/// default integrator (Network::step) uses. The models differ in a_i, b_i and the lateral signal.

#include <cstddef>
#include <span>
#include <string>

namespace binn::lattice {

enum class Model {
  Shunting,            ///< eq. (2.7): excitatory lateral connections; ascent (2.8)
  ShuntingInhibitory,  ///< eq. (2.17): inhibitory lateral connections, input J = −I; descent (2.18)
  Additive,            ///< eq. (2.23)
  AdditiveInhibitory,  ///< eq. (2.28) with the lateral sign the text describes (docs/models.md); descent
  Safety,              ///< eq. (3.4): excitatory + thresholded inhibitory (β, σ) connections
  SafetyAdditive,      ///< eq. (3.11)/(3.12)
  Glasius,             ///< eq. (2.33) with g of eq. (2.35): Glasius et al.'s Hopfield-type baseline
  MaxLateral,          ///< binn's exact option: the lateral sum replaced by a max (docs/models.md)
  GlasiusContinuous,   ///< binn's: eq. (2.33) with g continuous, γa up to a = 1/γ (docs/models.md): plans static maps
  ShuntingClearance,   ///< binn's: eq. (2.7)'s landscape, a next move that keeps clear (docs/models.md): always reaches
  ShuntingMargin,      ///< binn's: eq. (2.7) with inhibition near obstacles scaled to the excitation (docs/models.md): reaches, swings wide
};

/// The model whose dynamics (landscape) `m` runs: shunting-clearance runs eq. (2.7)'s; every
/// other model its own.
constexpr Model dynamics_of(Model m) { return m == Model::ShuntingClearance ? Model::Shunting : m; }

struct ModelInfo {
  Model model;
  const char* name;      ///< the name users select it by
  const char* equation;  ///< thesis equation
  const char* summary;
};
/// All models, in the order above.
std::span<const ModelInfo> models();
const char* to_string(Model m);
/// @throws ParameterError listing the allowed names.
Model model_from_string(const std::string& name);
/// True for the inhibitory variants, whose target is the valley: they plan by descent, eq. (2.18).
bool descends(Model m);
/// True for the models whose activity is bounded in [−D, B] (the shunting family and max-lateral).
bool bounded(Model m);

/// The decay A binn gives a robot whose lattice has a heading axis (holonomic robots and cars:
/// x, y, θ) where the scenario or `binn plan --A` sets none: with μ = 1 the thesis' A = 10 is
/// super-critical on the holonomic robot's 26-neighbour lattice (gain 1.91: a plateau,
/// docs/numerics.md); 50 is the thesis' own fig. 4.5 value (gain 0.38). One rule for scenarios
/// and `binn plan` (cars too: their six primitives are sub-critical at 10 as well, gain 0.48).
inline constexpr double kHeadingLatticeA = 50.0;

/// Parameters of every model. Defaults are the thesis' ch. 2 values (A = 10, B = D = 1, μ = 1,
/// E = 100) plus the ch. 3 safety pair and Glasius et al.'s γ; each model reads what it uses.
struct ModelParams {
  Model model{Model::Shunting};
  double A{10.0};     ///< passive decay rate, > 0 (1/time unit)
  double B{1.0};      ///< upper bound of activity, > 0
  double D{1.0};      ///< lower bound of activity is −D, > 0
  double E{100.0};    ///< external input magnitude of eq. (2.4), > 0; the thesis wants E >> B
  double mu{1.0};     ///< lateral weight scale μ of eq. (2.6), > 0 (Glasius: the uniform weight)
  double beta{1.0};   ///< safety: inhibitory weight ratio v = β w, eq. (3.3), in [0, 1]
  double sigma{-0.7}; ///< safety: threshold of the inhibitory connections, eq. (3.4), in [−10, 0]
  double gamma{0.1};  ///< glasius, glasius-continuous: slope of g, eq. (2.35), in (0, 1]
  double lambda{0.1}; ///< max-lateral: decay per unit of path length, weight e^(−λ d), in (0, 10]
  /// shunting-clearance: the next move's weight of clearance, in units of ln ξ per cell of
  /// clearance, in [0, 100] (0: the thesis' rule, eq. 2.8), and the clearance in cells beyond
  /// which more does not count, in [1, 1000] (docs/models.md).
  double clearance_weight{1.0};
  int clearance_cap{3};
  /// shunting-margin: the share of a cell's lateral excitation that inhibits it where it
  /// touches an obstacle (κ_i = margin·(B/D)·ramp_i, ramp 1 at clearance 1 falling to 0 at
  /// clearance_cap + 1), in [0, 0.99] (0: eq. 2.7 exactly; docs/models.md).
  double margin{0.8};
  /// What a cell freed of an obstacle starts from (binn's choice, docs/models.md "Freed cells"):
  /// Reset puts it at the resting level 0, so it passes the landscape's excitation on within
  /// one step; Recover keeps eq. (2.7)'s transient (it climbs back from ≈ −D at rate ~A and
  /// passes nothing on until it is positive: a wake that stalls robots behind moving obstacles).
  enum class Freed { Reset, Recover } freed{Freed::Reset};
  /// Accept a super-critical gain >= 1 (the activity saturates to a plateau and the gradient
  /// no longer points at the target; the thesis' A = 2 example does this on purpose).
  bool allow_supercritical{false};
  /// Reach at any distance (binn's, docs/numerics.md "Reach at any distance"): where the
  /// activity is too small for the number type (below 1e-280 in double, 1e-30 in float) the
  /// network carries its logarithm, so the landscape stays ordered however far the target is
  /// and a robot anywhere in the lattice climbs it. Above that nothing changes. false: the
  /// thesis' landscape as the number type holds it, which underflows to exactly 0 some
  /// hundreds of cells (double) or tens of cells (float) from the target.
  bool far_field{true};

  /// Checks each field the model uses. @throws ParameterError naming the field and its range.
  void validate() const;
  /// Gain of the linearised far field (ARCHITECTURE.md, "Numerical facts") for a neighbourhood
  /// with the given Σ(1/d), neighbour count and shortest connection:
  ///   shunting, safety: B·μ·Σ(1/d)/A;  shunting-inhibitory: D·μ·Σ(1/d)/A;
  ///   additive family: μ·Σ(1/d)/A;  glasius: γ·μ·k;  max-lateral: e^(−λ·d_min) (always < 1).
  double gain(double inverse_distance_sum, std::size_t neighbours, double min_distance = 1.0) const;
  /// validate(), then refuse gain >= 1 unless allow_supercritical.
  /// @throws ParameterError with the gain, the neighbour count and what to change.
  void validate_gain(double inverse_distance_sum, std::size_t neighbours, double min_distance = 1.0) const;
};

/// Lateral connection weight at distance d: μ/d, eq. (2.6); glasius: μ (uniform, Glasius et
/// al. 1996); max-lateral: e^(−λ d).
double connection_weight(const ModelParams& p, double d);

}  // namespace binn::lattice

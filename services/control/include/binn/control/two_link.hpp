#pragma once
/// The two-link planar arm of thesis ch. 6 (fig. 6.2) as a reference plant: point masses m1,
/// m2 at the distal ends of links l1, l2, gravity along −y, joint angles from +x (q2 relative
/// to link 1), Coulomb friction 0.5·sign(q̇) per joint (eq. 6.15) that the controller does
/// not model; fixed-step RK4 with the torque held over the step.

#include <Eigen/Dense>
#include <vector>

#include "binn/control/controller.hpp"

namespace binn::control {

struct TwoLinkParams {
  double l1{1.0}, l2{2.0};  ///< m
  double m1{2.0}, m2{1.0};  ///< kg (m2 includes a load at the tip)
  double g{9.81};           ///< m/s²
  double friction{0.5};     ///< N·m, eq. (6.15)
};

/// M(q), C(q, q̇) q̇ and G(q) of eq. (6.1) for the point-mass arm.
struct TwoLinkDynamics {
  Eigen::Matrix2d M;
  Eigen::Vector2d Cqd, G;
};
TwoLinkDynamics two_link_dynamics(const TwoLinkParams& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qd);

/// The regressor of eq. (6.14), Y(q, q̇, a) θ = M a + C q̇ + G, with
/// θ = (m2 l1 l2, m2 l2², m2 l2, (m1 + m2) l1, (m1 + m2) l1²). One deviation from the print:
/// its (1,1) Coriolis term reads s2 q̇2 (q̇1 + 2 q̇2); this arm's is s2 q̇2 (2 q̇1 + q̇2)
/// (docs/control.md) — `printed = true` gives the printed one.
Mat two_link_regressor(const Vec& q, const Vec& qd, const Vec& a, double g, bool printed = false);
/// The network's initial weights: n values uniform in [0, 1] from `seed` (a portable LCG, so
/// the same weights on every machine).
Vec initial_weights(Eigen::Index n, unsigned seed);
/// θ of the regressor above for these parameters.
Vec two_link_theta(const TwoLinkParams& p);

class TwoLinkArm {
 public:
  explicit TwoLinkArm(TwoLinkParams p) : p_(p) {}
  /// q̈ for torque tau at (q, q̇): M⁻¹ (τ − F − C q̇ − G).
  Eigen::Vector2d acceleration(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, const Eigen::Vector2d& tau) const;
  /// One RK4 step of dt with tau held.
  void step(const Eigen::Vector2d& tau, double dt);
  Eigen::Vector2d q{0, 0}, qd{0, 0};
  TwoLinkParams& params() { return p_; }
  /// End-effector position.
  Eigen::Vector2d tip() const;

 private:
  TwoLinkParams p_;
};

/// A desired elliptic end-effector path, centre (cx, cy), semi-axes (a, b), one lap per
/// 2π/ω s, turned into joint space by inverse kinematics (elbow sign fixed): q_d, q̇_d, q̈_d.
struct Ellipse {
  double cx{1.5}, cy{0.5}, a{0.6}, b{0.4}, omega{1.0};
  double elbow{1.0};  ///< sign of q2
  void joints(const TwoLinkParams& p, double t, Eigen::Vector2d& q, Eigen::Vector2d& qd, Eigen::Vector2d& qdd) const;
  Eigen::Vector2d point(double t) const;
};

/// One control step of a tracking run.
struct TrackSample {
  double t;
  Eigen::Vector2d q, e;      ///< joint position and error q_d − q
  Eigen::Vector2d tip, tip_d;
  Torque torque;
};

struct TrackRun {
  std::vector<TrackSample> samples;
  bool diverged{false};   ///< stopped: |e| > 10 rad, |W| > 1e6 or a non-finite value
  std::size_t diverged_at{0};
};

struct TrackOptions {
  Law law{Law::A};
  Gains gains;
  TwoLinkParams arm{};
  Ellipse path{};
  double dt{0.01};           ///< s: the controller and the plant's RK4 step
  std::size_t steps{1256};   ///< two laps of 628
  unsigned seed{1};          ///< W0 uniform in [0, 1]
  double start_fraction{0.8};  ///< q(0) = 0.8 q_d(0)
  std::size_t change_at{0};  ///< 0: never; else the step at which m2 becomes new_m2
  double new_m2{1.0};
};

/// Tracks the ellipse with the controller on the two-link plant (thesis ch. 6 case study).
TrackRun track_ellipse(const TrackOptions& o);

/// RMS of |e| (Euclidean over the joints) over samples [from, to).
double rms_error(const TrackRun& r, std::size_t from, std::size_t to);

}  // namespace binn::control

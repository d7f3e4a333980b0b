#pragma once
/// The neural-network + PD controller of thesis ch. 6 for an n-joint manipulator whose
/// dynamics are linear in their parameters, M q̈ + C q̇ + G = Y(q, q̇, q̈) θ (eq. 6.2). The
/// network is single-layer: its input is the regressor Y (n × r), its weights W (r) play θ.
///
///  - Law A (eq. 6.3–6.5, learning 6.13): τ = Y(q, q̇, q̈_d) W + Kp e + Kd ė, e = q_d − q,
///    Ẇ = Γ Yᵀ Bᵀ P e with B = Kd⁻¹ (q̈_d in place of the unmeasured q̈, as the thesis does).
///  - Law B (eq. 6.16–6.21, learning 6.29), no acceleration needed: q̇_r = q̇_d + K e,
///    q̈_r = q̈_d + K ė (K = Kd⁻¹ Kp, eq. 6.17–6.18), s = q̇ − q̇_r (6.20),
///    τ = Y(q, q̇, q̈_r) W − Kd s (6.21), Ẇ = −Γ Yᵀ s (6.29).
/// W is updated once per control step (explicit Euler over the step, as in the thesis'
/// "the weights update once when the robot moves one step").

#include <Eigen/Dense>
#include <functional>
#include <stdexcept>
#include <string>

namespace binn::control {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

/// Bad controller parameters: the message names the field and what was expected.
class ControlError : public std::invalid_argument {
 public:
  explicit ControlError(const std::string& what) : std::invalid_argument(what) {}
};

/// The regressor Y(q, q̇, a) (n × r), where `a` is the acceleration it stands for (q̈_d for
/// law A, q̈_r for law B).
using Regressor = std::function<Mat(const Vec& q, const Vec& qd, const Vec& a)>;

enum class Law { A, B };

struct Gains {
  Mat Kp, Kd;   ///< n × n, positive definite
  Mat P;        ///< n × n, positive definite (law A's Lyapunov weight, eq. 6.9)
  Mat Gamma;    ///< r × r, positive definite learning rate
  bool use_nn{true};  ///< false: PD alone (fig. 6.5)
  bool use_pd{true};  ///< false: the network alone (the thesis: unstable)
};

/// One control step's output, split as the thesis plots it (figs. 6.4, 6.8C).
struct Torque {
  Vec total, nn, pd;
};

class Controller {
 public:
  /// @throws ControlError if a gain is not square of the right size, not symmetric or not
  /// positive definite, or W0 has the wrong size.
  Controller(Law law, Gains gains, Regressor Y, Vec W0);

  /// Torque for the measured (q, q̇) against the desired (q_d, q̇_d, q̈_d); then the weights
  /// learn over dt.
  Torque step(const Vec& q, const Vec& qdot, const Vec& q_d, const Vec& qdot_d, const Vec& qddot_d, double dt);

  const Vec& weights() const { return W_; }
  Law law() const { return law_; }

 private:
  Law law_;
  Gains g_;
  Regressor Y_;
  Vec W_;
  Mat K_;   // Kd⁻¹ Kp
  Mat BP_;  // (Kd⁻¹)ᵀ P  (law A: Bᵀ P)
};

/// @throws ControlError unless m is n × n, symmetric and positive definite.
void require_positive_definite(const Mat& m, Eigen::Index n, const std::string& name);

}  // namespace binn::control

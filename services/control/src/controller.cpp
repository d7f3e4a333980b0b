#include "binn/control/controller.hpp"

#include <cmath>

namespace binn::control {

void require_positive_definite(const Mat& m, Eigen::Index n, const std::string& name) {
  if (m.rows() != n || m.cols() != n)
    throw ControlError(name + ": expected " + std::to_string(n) + " x " + std::to_string(n) + ", got " +
                       std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
  if (!m.allFinite()) throw ControlError(name + ": expected finite entries");
  if (!m.isApprox(m.transpose(), 1e-12)) throw ControlError(name + ": expected a symmetric matrix");
  Eigen::LLT<Mat> llt(m);
  if (llt.info() != Eigen::Success) throw ControlError(name + ": expected a positive definite matrix");
}

Controller::Controller(Law law, Gains gains, Regressor Y, Vec W0) : law_(law), g_(std::move(gains)), Y_(std::move(Y)), W_(std::move(W0)) {
  const Eigen::Index n = g_.Kp.rows(), r = W_.size();
  if (n == 0) throw ControlError("Kp: expected an n x n matrix, n >= 1");
  if (!Y_) throw ControlError("regressor: missing");
  require_positive_definite(g_.Kp, n, "Kp");
  require_positive_definite(g_.Kd, n, "Kd");
  if (law_ == Law::A) require_positive_definite(g_.P, n, "P");
  require_positive_definite(g_.Gamma, r, "Gamma (r x r, r = the size of W0)");
  const Mat Kd_inv = g_.Kd.inverse();
  K_ = Kd_inv * g_.Kp;                 // K = Kd⁻¹ Kp, eq. (6.7)
  if (law_ == Law::A) BP_ = Kd_inv.transpose() * g_.P;  // Bᵀ P, B = Kd⁻¹, eq. (6.13)
}

Torque Controller::step(const Vec& q, const Vec& qdot, const Vec& q_d, const Vec& qdot_d, const Vec& qddot_d, double dt) {
  const Vec e = q_d - q, edot = qdot_d - qdot;
  Torque t;
  if (law_ == Law::A) {
    const Mat Y = Y_(q, qdot, qddot_d);                  // eq. (6.14): q̈_d for q̈
    t.pd = g_.Kp * e + g_.Kd * edot;                     // eq. (6.4)
    t.nn = Y * W_;                                       // eq. (6.5)
    if (g_.use_nn) W_ += dt * (g_.Gamma * Y.transpose() * BP_ * e);  // eq. (6.13)
  } else {
    const Vec qddot_r = qddot_d + K_ * edot;             // eq. (6.18)
    const Vec qdot_r = qdot_d + K_ * e;                  // eq. (6.17)
    const Vec s = qdot - qdot_r;                         // eq. (6.20)
    const Mat Y = Y_(q, qdot, qddot_r);                  // eq. (6.16)
    t.pd = -g_.Kd * s;                                   // eq. (6.19)
    t.nn = Y * W_;
    if (g_.use_nn) W_ -= dt * (g_.Gamma * Y.transpose() * s);  // eq. (6.29)
  }
  if (!g_.use_nn) t.nn.setZero();
  if (!g_.use_pd) t.pd.setZero();
  t.total = t.nn + t.pd;                                 // eq. (6.3) / (6.21)
  return t;
}

}  // namespace binn::control

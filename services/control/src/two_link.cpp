#include "binn/control/two_link.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace binn::control {

TwoLinkDynamics two_link_dynamics(const TwoLinkParams& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const double c1 = std::cos(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]), c12 = std::cos(q[0] + q[1]);
  const double h = p.m2 * p.l1 * p.l2 * s2;
  TwoLinkDynamics d;
  d.M(0, 0) = (p.m1 + p.m2) * p.l1 * p.l1 + p.m2 * p.l2 * p.l2 + 2 * p.m2 * p.l1 * p.l2 * c2;
  d.M(0, 1) = d.M(1, 0) = p.m2 * p.l2 * p.l2 + p.m2 * p.l1 * p.l2 * c2;
  d.M(1, 1) = p.m2 * p.l2 * p.l2;
  d.Cqd = {-h * qd[1] * (2 * qd[0] + qd[1]), h * qd[0] * qd[0]};
  d.G = {(p.m1 + p.m2) * p.g * p.l1 * c1 + p.m2 * p.g * p.l2 * c12, p.m2 * p.g * p.l2 * c12};
  return d;
}

Mat two_link_regressor(const Vec& q, const Vec& qd, const Vec& a, double g, bool printed) {
  const double c1 = std::cos(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]), c12 = std::cos(q[0] + q[1]);
  Mat Y(2, 5);
  const double coriolis = printed ? qd[1] * (qd[0] + 2 * qd[1]) : qd[1] * (2 * qd[0] + qd[1]);
  // eq. (6.14)
  Y << c2 * (2 * a[0] + a[1]) - s2 * coriolis, a[0] + a[1], g * c12, g * c1, a[0],
       c2 * a[0] + s2 * qd[0] * qd[0],         a[0] + a[1], g * c12, 0.0,    0.0;
  return Y;
}

Vec two_link_theta(const TwoLinkParams& p) {
  Vec th(5);
  th << p.m2 * p.l1 * p.l2, p.m2 * p.l2 * p.l2, p.m2 * p.l2, (p.m1 + p.m2) * p.l1, (p.m1 + p.m2) * p.l1 * p.l1;
  return th;
}

Eigen::Vector2d TwoLinkArm::acceleration(const Eigen::Vector2d& q_, const Eigen::Vector2d& qd_, const Eigen::Vector2d& tau) const {
  const auto d = two_link_dynamics(p_, q_, qd_);
  auto sgn = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
  const Eigen::Vector2d F{p_.friction * sgn(qd_[0]), p_.friction * sgn(qd_[1])};  // eq. (6.15)
  return d.M.ldlt().solve(tau - F - d.Cqd - d.G);                                  // eq. (6.1)
}

void TwoLinkArm::step(const Eigen::Vector2d& tau, double dt) {
  const Eigen::Vector2d k1q = qd, k1v = acceleration(q, qd, tau);
  const Eigen::Vector2d k2q = qd + 0.5 * dt * k1v, k2v = acceleration(q + 0.5 * dt * k1q, k2q, tau);
  const Eigen::Vector2d k3q = qd + 0.5 * dt * k2v, k3v = acceleration(q + 0.5 * dt * k2q, k3q, tau);
  const Eigen::Vector2d k4q = qd + dt * k3v, k4v = acceleration(q + dt * k3q, k4q, tau);
  q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
  qd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

Eigen::Vector2d TwoLinkArm::tip() const {
  return {p_.l1 * std::cos(q[0]) + p_.l2 * std::cos(q[0] + q[1]), p_.l1 * std::sin(q[0]) + p_.l2 * std::sin(q[0] + q[1])};
}

Eigen::Vector2d Ellipse::point(double t) const { return {cx + a * std::cos(omega * t), cy + b * std::sin(omega * t)}; }

void Ellipse::joints(const TwoLinkParams& p, double t, Eigen::Vector2d& q, Eigen::Vector2d& qd, Eigen::Vector2d& qdd) const {
  const double w = omega, ct = std::cos(w * t), st = std::sin(w * t);
  const Eigen::Vector2d x{cx + a * ct, cy + b * st}, xd{-a * w * st, b * w * ct}, xdd{-a * w * w * ct, -b * w * w * st};
  const double c2 = (x.squaredNorm() - p.l1 * p.l1 - p.l2 * p.l2) / (2 * p.l1 * p.l2);
  q[1] = elbow * std::acos(std::clamp(c2, -1.0, 1.0));
  q[0] = std::atan2(x[1], x[0]) - std::atan2(p.l2 * std::sin(q[1]), p.l1 + p.l2 * std::cos(q[1]));
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  Eigen::Matrix2d J;
  J << -p.l1 * s1 - p.l2 * s12, -p.l2 * s12, p.l1 * c1 + p.l2 * c12, p.l2 * c12;
  qd = J.partialPivLu().solve(xd);
  const double w12 = qd[0] + qd[1];
  Eigen::Matrix2d Jd;
  Jd << -p.l1 * c1 * qd[0] - p.l2 * c12 * w12, -p.l2 * c12 * w12, -p.l1 * s1 * qd[0] - p.l2 * s12 * w12, -p.l2 * s12 * w12;
  qdd = J.partialPivLu().solve(xdd - Jd * qd);
}

Vec initial_weights(Eigen::Index n, unsigned seed) {
  Vec W0(n);
  std::uint64_t x = seed * 6364136223846793005ull + 1442695040888963407ull;
  for (Eigen::Index i = 0; i < n; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    W0[i] = static_cast<double>(x >> 11) / static_cast<double>(1ull << 53);
  }
  return W0;
}

TrackRun track_ellipse(const TrackOptions& o) {
  TwoLinkArm arm(o.arm);
  Eigen::Vector2d qd0, vd0, ad0;
  o.path.joints(o.arm, 0.0, qd0, vd0, ad0);
  arm.q = o.start_fraction * qd0;
  arm.qd.setZero();
  const Vec W0 = initial_weights(5, o.seed);
  const double g = o.arm.g;
  Controller c(o.law, o.gains, [g](const Vec& q, const Vec& v, const Vec& a) { return two_link_regressor(q, v, a, g); }, W0);
  TrackRun run;
  run.samples.reserve(o.steps);
  for (std::size_t k = 0; k < o.steps; ++k) {
    const double t = static_cast<double>(k) * o.dt;
    if (o.change_at > 0 && k == o.change_at) arm.params().m2 = o.new_m2;  // picks up / drops a load
    Eigen::Vector2d q_d, v_d, a_d;
    o.path.joints(o.arm, t, q_d, v_d, a_d);
    TrackSample s;
    s.t = t;
    s.q = arm.q;
    s.e = q_d - arm.q;
    s.tip = arm.tip();
    s.tip_d = o.path.point(t);
    s.torque = c.step(arm.q, arm.qd, q_d, v_d, a_d, o.dt);
    const bool bad = !s.e.allFinite() || !s.torque.total.allFinite() || s.e.norm() > 10.0 || !c.weights().allFinite() ||
                     c.weights().norm() > 1e6;
    if (bad) {
      run.diverged = true;
      run.diverged_at = k;
      return run;
    }
    run.samples.push_back(s);
    arm.step(s.torque.total, o.dt);
  }
  return run;
}

double rms_error(const TrackRun& r, std::size_t from, std::size_t to) {
  to = std::min(to, r.samples.size());
  if (from >= to) return 0.0;
  double sum = 0;
  for (std::size_t k = from; k < to; ++k) sum += r.samples[k].e.squaredNorm();
  return std::sqrt(sum / static_cast<double>(to - from));
}

}  // namespace binn::control

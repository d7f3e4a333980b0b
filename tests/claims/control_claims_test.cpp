// Thesis ch. 6: the NN + PD controller on the two-link arm (l1 = 1 m, l2 = 2 m, m1 = 2 kg,
// m2 = 1 kg, Coulomb friction 0.5 N·m unmodelled), tracking an ellipse inside the reachable
// annulus at 628 steps of 0.01 s per lap; Kp = 100 I, Kd = 14 I, P = I, Γ = 15 I, W0 uniform in
// [0, 1] (seed 1), q(0) = 0.8 q_d(0). Figures measured here: docs/reproduction.md, docs/control.md.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "binn/control/two_link.hpp"

namespace binn::control {
namespace {

constexpr std::size_t kLap = 628;

Gains gains(double kp, double kd, double gamma, bool nn = true, bool pd = true) {
  Gains g;
  g.Kp = kp * Mat::Identity(2, 2);
  g.Kd = kd * Mat::Identity(2, 2);
  g.P = Mat::Identity(2, 2);
  g.Gamma = gamma * Mat::Identity(5, 5);
  g.use_nn = nn;
  g.use_pd = pd;
  return g;
}

TrackOptions thesis(Law law = Law::A) {
  TrackOptions o;
  o.law = law;
  o.gains = law == Law::A ? gains(100, 14, 15) : gains(100, 20, 10);  // §6.3 / §6.4
  return o;
}

// m2 becomes new_m2 a quarter into lap 2 (figs. 6.7-6.8).
TrackOptions load_change(double new_m2) {
  TrackOptions o = thesis();
  o.change_at = kLap + kLap / 4;
  o.new_m2 = new_m2;
  return o;
}

double max_error(const TrackRun& r, std::size_t a, std::size_t b) {
  double m = 0;
  for (std::size_t k = a; k < std::min(b, r.samples.size()); ++k) m = std::max(m, r.samples[k].e.norm());
  return m;
}

// Mean |τ| of the PD (pd = true) or network part on a joint over steps [a, b).
double mean_torque(const TrackRun& r, std::size_t a, std::size_t b, bool pd, int joint) {
  double s = 0;
  for (std::size_t k = a; k < b; ++k) s += std::abs((pd ? r.samples[k].torque.pd : r.samples[k].torque.nn)[joint]);
  return s / static_cast<double>(b - a);
}

TEST(Control, RegressorTimesThetaIsTheArmsDynamics) {
  TwoLinkParams p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  double printed_gap = 0;
  for (int i = 0; i < 100; ++i) {
    Vec q(2), v(2), a(2);
    q << u(rng), u(rng);
    v << u(rng), u(rng);
    a << u(rng), u(rng);
    const auto d = two_link_dynamics(p, q, v);
    const Eigen::Vector2d tau = d.M * a + d.Cqd + d.G;  // eq. (6.1)
    EXPECT_LT((two_link_regressor(q, v, a, p.g) * two_link_theta(p) - tau).norm(), 1e-10);  // eq. (6.2)
    printed_gap = std::max(printed_gap, (two_link_regressor(q, v, a, p.g, true) * two_link_theta(p) - tau).norm());
  }
  EXPECT_GT(printed_gap, 0.1) << "eq. (6.14) as printed is not this arm's Coriolis term (docs/control.md)";
}

TEST(Control, GainsMustBePositiveDefinite) {
  auto Y = [](const Vec& q, const Vec& v, const Vec& a) { return two_link_regressor(q, v, a, 9.81); };
  Gains g = gains(100, 14, 15);
  g.Kp(1, 1) = -1;
  try {
    Controller c(Law::A, g, Y, Vec::Zero(5));
    FAIL() << "accepted";
  } catch (const ControlError& e) {
    EXPECT_STREQ(e.what(), "Kp: expected a positive definite matrix");
  }
  g = gains(100, 14, 15);
  g.Kd(0, 1) = 3;
  EXPECT_THROW(Controller(Law::A, g, Y, Vec::Zero(5)), ControlError);
  g = gains(100, 14, 15);
  try {
    Controller c(Law::A, g, Y, Vec::Zero(4));
    FAIL() << "accepted";
  } catch (const ControlError& e) {
    EXPECT_NE(std::string(e.what()).find("Gamma (r x r, r = the size of W0): expected 4 x 4, got 5 x 5"), std::string::npos) << e.what();
  }
}

// Figs. 6.3, 6.4, 6.6: the error falls during lap 1 and lap 2 is better; PD carries the start,
// the network the rest.
TEST(Control, Fig6_3_6_6_NnPlusPdLearnsAndLapTwoIsBetter) {
  const TrackRun r = track_ellipse(thesis());
  ASSERT_FALSE(r.diverged);
  const double e0 = r.samples[0].e.norm(), lap1 = rms_error(r, 0, kLap), lap2 = rms_error(r, kLap, 2 * kLap);
  EXPECT_NEAR(e0, 0.381, 0.001) << "20 % off q_d(0)";
  EXPECT_LT(max_error(r, kLap / 2, kLap), 0.5 * e0) << "second half of lap 1";
  EXPECT_LT(lap2, 0.65 * lap1) << "lap 1 RMS " << lap1 << " rad, lap 2 " << lap2;
  EXPECT_LT(lap2, 0.08);
  EXPECT_LT(r.samples.back().e.norm(), 0.12);
  EXPECT_GT(mean_torque(r, 0, 30, true, 0), mean_torque(r, 0, 30, false, 0)) << "PD dominates the first 0.3 s (joint 1)";
  for (int j = 0; j < 2; ++j)
    EXPECT_GT(mean_torque(r, kLap, 2 * kLap, false, j), 2.5 * mean_torque(r, kLap, 2 * kLap, true, j)) << "joint " << j + 1;
}

// Fig. 6.5: PD alone, same gains, tracks clearly worse.
TEST(Control, Fig6_5_PdAloneTracksClearlyWorse) {
  TrackOptions pd = thesis();
  pd.gains.use_nn = false;
  const double with_nn = rms_error(track_ellipse(thesis()), kLap, 2 * kLap);
  const double alone = rms_error(track_ellipse(pd), kLap, 2 * kLap);
  EXPECT_GT(alone, 3.0 * with_nn) << "PD alone lap-2 RMS " << alone << " rad vs " << with_nn;
}

// §6.3.1: the network alone (no PD loop) is unstable — detected and reported, no NaN, no hang.
TEST(Control, NetworkAloneDivergesAndTheRunSaysSo) {
  TrackOptions nn = thesis();
  nn.gains.use_pd = false;
  const TrackRun r = track_ellipse(nn);
  EXPECT_TRUE(r.diverged);
  EXPECT_LT(r.diverged_at, kLap) << "within the first lap";
  for (const auto& s : r.samples) ASSERT_TRUE(s.e.allFinite());
}

// Fig. 6.7: picking up 1 kg a quarter into lap 2 (m2 1 -> 2 kg): the error spikes and comes back.
TEST(Control, Fig6_7_LoadPickedUpErrorSpikesAndRecovers) {
  const TrackOptions o = load_change(2.0);
  const TrackRun r = track_ellipse(o);
  ASSERT_FALSE(r.diverged);
  const double before = max_error(r, kLap, o.change_at), before_rms = rms_error(r, kLap, o.change_at);
  EXPECT_GT(max_error(r, o.change_at, o.change_at + 200), 2.0 * before) << "the spike";
  // Back within 2 s to an error near the one before (heavier now: measured 1.36x the RMS before).
  EXPECT_LT(rms_error(r, o.change_at + 200, 2 * kLap), 1.5 * before_rms) << "before: RMS " << before_rms;
  EXPECT_LT(max_error(r, o.change_at + 200, 2 * kLap), 0.8 * max_error(r, o.change_at, o.change_at + 200));
  EXPECT_GT(mean_torque(r, o.change_at, o.change_at + 30, true, 1), 2.0 * mean_torque(r, o.change_at - 85, o.change_at, true, 1))
      << "PD torque on joint 2 jumps";
}

// Fig. 6.8: dropping 0.5 kg (m2 1 -> 0.5 kg): the PD share of joint 2's torque spikes, then
// the network takes over again.
TEST(Control, Fig6_8_LoadDroppedPdShareSpikesThenDecays) {
  const TrackOptions o = load_change(0.5);
  const TrackRun r = track_ellipse(o);
  ASSERT_FALSE(r.diverged);
  auto pd_share = [&](std::size_t a, std::size_t b) {
    const double pd = mean_torque(r, a, b, true, 1), nn = mean_torque(r, a, b, false, 1);
    return pd / (pd + nn);
  };
  const double before = pd_share(o.change_at - 85, o.change_at), spike = pd_share(o.change_at, o.change_at + 30);
  const double later = pd_share(2 * kLap - 100, 2 * kLap);
  EXPECT_GT(spike, 2.0 * before) << "before " << before << ", just after " << spike;
  EXPECT_LT(later, 0.7 * spike) << "the network's share recovers: " << later;
  EXPECT_LT(rms_error(r, 2 * kLap - 200, 2 * kLap), 2.0 * rms_error(r, kLap, o.change_at));
}

// Fig. 6.9: the alternative law (no acceleration needed), Kp = 100 I, Kd = 20 I, Γ = 10 I. The
// thesis: "a similar level of real-time fine motion control" as law A. binn: law B tracks far
// better than law A (lap-2 RMS 0.0063 against 0.069 rad, 11x), not at a similar level: a
// deviation (docs/reproduction.md; law A as printed does not reach "near zero", fig. 6.3's row).
// Asserted as measured: law B at least 3x better than law A, and finely (the target of fig. 6.3).
TEST(Control, Fig6_9_MeasuredDeviation_TheAlternativeLawTracksFarBetter) {
  const TrackRun b = track_ellipse(thesis(Law::B));
  ASSERT_FALSE(b.diverged);
  const double lap2_b = rms_error(b, kLap, 2 * kLap), lap2_a = rms_error(track_ellipse(thesis()), kLap, 2 * kLap);
  EXPECT_LT(3 * lap2_b, lap2_a) << "law B lap-2 RMS " << lap2_b << " rad vs law A " << lap2_a;
  EXPECT_LT(lap2_b, 0.02);
  EXPECT_LT(b.samples.back().e.norm(), 0.01);
}

}  // namespace
}  // namespace binn::control

// Forward-model property tests of the two-sample solvers: draw a pose, compute both RSS values
// with the channel model, solve, and compare positions with the truth.
#include "v2vlp/localization/two_sample.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/noise.hpp"

namespace v2vlp {
namespace {

// Noiseless position error. The closed forms and the TOMS 748 roots are accurate to a few ulp of
// the angle (~1e-15 rad); the intersection of the two iso-contours amplifies that by its
// conditioning (up to ~1e3 for the awkward draws below) and by the range (<= 30 m): ~1e-11 m.
constexpr double kNoiselessTolM = 1e-9;
// Tiny rotations (1 mrad to 1 deg): the closed forms' conditioning grows as 1/delta, so the
// same rounding is amplified ~1e3 more. Still three orders below the 1e-6 (relative) promise.
constexpr double kRoundingSafety = 1000.0;
// Every returned candidate must reproduce both measured RSS values through the model.
constexpr double kRssRelTol = 1e-9;

const double kOrders[] = {1.0, 1.5, 2.0, 3.0, 4.7, 11.0};

struct Draw {
  Channel channel = Channel::from_constants(1e-4, 1.0, 0.0, 1.0);
  TwoSampleMeasurement meas;
  Eigen::Vector2d truth;  // LED minus photodiode at sample 2
  double range1 = 0.0;
  double truth_bearing = 0.0;
};

enum class Kind { rx, tx, both, range };
enum class Flavour { typical, fov_edge, tiny_rotation, north_wrap };

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  // m: every listed order in turn, then random real orders.
  double order(int i) { return i % 8 < 6 ? kOrders[i % 8] : uniform(0.3, 20.0); }

  Draw draw(Kind kind, Flavour flavour, int i) {
    const double m = order(i);
    const double fov = deg_to_rad(uniform(15.0, 89.0));   // below 90 deg
    const double k = uniform(1e-5, 1e-3);                  // P_t A g (m+1) / 2pi for ~0.1-10 W LEDs
    Draw d;
    d.channel = Channel::from_constants(k, m, 0.0, fov);
    const double range2 = uniform(0.3, 30.0);
    const double bearing = uniform(-kPi, kPi);
    // Angle limits: keep phi where cos^m(phi) is not below ~1e-12 of its peak (a light that
    // faint is below any sensitivity and its RSS would not be measured at all).
    const double phi_lim = std::min(kPi / 2 * 0.999, std::acos(std::pow(1e-12, 1.0 / m)));
    auto angle_in = [&](double lim) {
      if (flavour == Flavour::fov_edge && uniform(0, 1) < 0.5) return std::copysign(lim * (1 - 1e-6), uniform(-1, 1));
      return uniform(-lim, lim) * 0.9999;
    };
    const double th1 = angle_in(fov), ph1 = angle_in(phi_lim);
    double th2 = th1, ph2 = ph1;
    auto rotate = [&](double a1, double lim) {
      if (flavour == Flavour::tiny_rotation) {
        const double r = std::copysign(uniform(1.2e-3, deg_to_rad(1.0)), uniform(-1, 1));
        return std::abs(a1 - r) < lim ? a1 - r : a1 + r;
      }
      double a2;
      do a2 = angle_in(lim);
      while (std::abs(a2 - a1) < deg_to_rad(2.0));
      return a2;
    };
    if (kind == Kind::rx || kind == Kind::both) th2 = rotate(th1, fov);
    if (kind == Kind::tx || kind == Kind::both) ph2 = rotate(ph1, phi_lim);
    // Boresights from the angles: theta = b - D, phi = b + pi - L.
    d.meas.pd_yaw1 = wrap_pi(bearing - th1);
    d.meas.pd_yaw2 = wrap_pi(bearing - th2);
    d.meas.led_yaw1 = wrap_pi(bearing + kPi - ph1);
    d.meas.led_yaw2 = wrap_pi(bearing + kPi - ph2);
    if (flavour == Flavour::north_wrap) {
      // Rotate the whole scene so that the photodiode's first heading is 359.x deg; its rotation
      // then crosses north (only for the rotation draws: 359 -> 1 style).
      const double shift = heading_deg_to_yaw(359.0 + uniform(0.0, 0.99)) - d.meas.pd_yaw1;
      for (double* y : {&d.meas.pd_yaw1, &d.meas.pd_yaw2, &d.meas.led_yaw1, &d.meas.led_yaw2}) *y = wrap_pi(*y + shift);
      d.truth_bearing = wrap_pi(bearing + shift);
    } else {
      d.truth_bearing = bearing;
    }
    d.truth = range2 * Eigen::Vector2d(std::cos(d.truth_bearing), std::sin(d.truth_bearing));
    d.range1 = range2;
    if (kind == Kind::range) {
      d.range1 = uniform(0.3, 30.0);
      d.meas.range_change_m = range2 - d.range1;
    }
    const LinkAngles a1 = link_angles(d.truth_bearing, d.meas.led_yaw1, d.meas.pd_yaw1);
    const LinkAngles a2 = link_angles(d.truth_bearing, d.meas.led_yaw2, d.meas.pd_yaw2);
    const double q1 = d.channel.received_power(d.range1, a1).value();
    const double q2 = d.channel.received_power(range2, a2).value();
    // N > 0: a residual offset from 1 % to 10x the weaker light. An offset far above the light
    // would leave P - N to rounding: a reading no receiver could resolve.
    const double n = uniform(0.01, 10.0) * std::min(q1, q2);
    d.channel = Channel::from_constants(k, m, n, fov);
    d.meas.rss1_w = q1 + n;
    d.meas.rss2_w = q2 + n;
    return d;
  }

 private:
  Rng rng_;
};

// The position error that rounding the two readings to doubles alone can cause: the first-order
// propagation |J^-1 diag(P1, P2)| u of a relative perturbation u (one ulp) of each reading through
// the forward model's Jacobian J = d(P1, P2)/d(east, north) at the truth (central differences of
// the channel model; independent of the solver). No algorithm does better than this on draws
// where the iso-contours cross at a grazing angle or one reading barely depends on the position.
double input_rounding_error(const Draw& d) {
  const double eps = d.meas.range_change_m.value_or(0.0);
  const auto model = [&](const Eigen::Vector2d& p) {
    const double r2 = p.norm(), b = std::atan2(p.y(), p.x());
    const double p1 = d.channel.received_power(r2 - eps, link_angles(b, d.meas.led_yaw1, d.meas.pd_yaw1)).value_or(0.0);
    const double p2 = d.channel.received_power(r2, link_angles(b, d.meas.led_yaw2, d.meas.pd_yaw2)).value_or(0.0);
    return Eigen::Vector2d(p1, p2);
  };
  const double h = 1e-7 * d.truth.norm();
  Eigen::Matrix2d j;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d dp = Eigen::Vector2d::Zero();
    dp[k] = h;
    j.col(k) = (model(d.truth + dp) - model(d.truth - dp)) / (2 * h);
  }
  const Eigen::Matrix2d sens = j.inverse() * Eigen::Vector2d(d.meas.rss1_w, d.meas.rss2_w).asDiagonal();
  return sens.operatorNorm() * std::numeric_limits<double>::epsilon();
}

double best_error(const TwoSampleSolution& s, const Eigen::Vector2d& truth) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : s.candidates) best = std::min(best, (c.position - truth).norm());
  return best;
}

// Each candidate, pushed back through the model, must reproduce both readings.
void expect_candidates_reproduce_rss(const Draw& d, const TwoSampleSolution& s) {
  for (const auto& c : s.candidates) {
    const double r1 = d.meas.range_change_m ? c.range_m - *d.meas.range_change_m : c.range_m;
    const auto p1 = d.channel.received_power(r1, c.angles1);
    const auto p2 = d.channel.received_power(c.range_m, c.angles2);
    ASSERT_TRUE(p1 && p2) << "a candidate outside the admissible angles";
    const double n = d.channel.noise_w();
    EXPECT_NEAR(*p1 - n, d.meas.rss1_w - n, kRssRelTol * (d.meas.rss1_w - n));
    EXPECT_NEAR(*p2 - n, d.meas.rss2_w - n, kRssRelTol * (d.meas.rss2_w - n));
  }
}

struct PropertyCase {
  Kind kind;
  Flavour flavour;
  const char* name;
};

class TwoSampleProperty : public ::testing::TestWithParam<PropertyCase> {};

constexpr int kDrawsPerCase = 3000;

TEST_P(TwoSampleProperty, SolverRecoversTheForwardModelPoseAmongItsCandidates) {
  const auto pc = GetParam();
  Generator gen(1000 + static_cast<int>(pc.kind) * 10 + static_cast<int>(pc.flavour));
  int unique = 0, allowance = 0;
  double worst = 0.0, ratio_max = 0.0;
  for (int i = 0; i < kDrawsPerCase; ++i) {
    const Draw d = gen.draw(pc.kind, pc.flavour, i);
    const TwoSampleSolver solver(d.channel);
    const TwoSampleSolution s = solver.solve(d.meas);
    const TwoSampleMethod expected = pc.kind == Kind::rx ? TwoSampleMethod::rx_rotation
                                     : pc.kind == Kind::tx ? TwoSampleMethod::tx_rotation
                                     : pc.kind == Kind::both ? TwoSampleMethod::both_rotation
                                                              : TwoSampleMethod::range_change;
    ASSERT_EQ(s.method, expected) << "draw " << i;
    ASSERT_EQ(s.status, SolveStatus::ok) << "draw " << i << ": " << s.message;
    const double err = best_error(s, d.truth);
    const double rounding = input_rounding_error(d);
    ratio_max = std::max(ratio_max, err / rounding);
    const double tol = std::max(kNoiselessTolM, kRoundingSafety * rounding);
    allowance += tol > kNoiselessTolM;
    ASSERT_LE(err, tol) << "draw " << i << " m=" << d.channel.lambertian_order() << " range=" << d.truth.norm()
                        << " rounding=" << rounding << " a1=" << link_angles(d.truth_bearing, d.meas.led_yaw1, d.meas.pd_yaw1).irradiance
                        << "," << link_angles(d.truth_bearing, d.meas.led_yaw1, d.meas.pd_yaw1).incidence
                        << " a2=" << link_angles(d.truth_bearing, d.meas.led_yaw2, d.meas.pd_yaw2).irradiance
                        << "," << link_angles(d.truth_bearing, d.meas.led_yaw2, d.meas.pd_yaw2).incidence << " fov=" << d.channel.fov_rad()
                        << " N/P1=" << d.channel.noise_w()/d.meas.rss1_w
                        << " candidates=" << s.candidates.size();
    expect_candidates_reproduce_rss(d, s);
    worst = std::max(worst, err);
    unique += s.candidates.size() == 1;
    if (pc.kind == Kind::rx || pc.kind == Kind::tx) {
      ASSERT_EQ(s.candidates.size(), 1u) << "non-simultaneous rotations have a unique solution";
      ASSERT_EQ(s.roots_before_filters, 1);
    }
    if (pc.kind == Kind::range) {
      ASSERT_LE(s.candidates.size(), 2u) << "a circle meets a convex iso-contour twice";
    }
  }
  RecordProperty("worst_error_m", std::to_string(worst));
  RecordProperty("unique_share", std::to_string(static_cast<double>(unique) / kDrawsPerCase));
  std::printf("%s: worst %.3g m, worst error/rounding %.3g, %d of %d draws ill-conditioned beyond 1e-9 m\n", pc.name,
              worst, ratio_max, allowance, kDrawsPerCase);
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, TwoSampleProperty,
    ::testing::Values(PropertyCase{Kind::rx, Flavour::typical, "RxRotation"},
                      PropertyCase{Kind::rx, Flavour::fov_edge, "RxRotationAtFovEdge"},
                      PropertyCase{Kind::rx, Flavour::tiny_rotation, "RxTinyRotation"},
                      PropertyCase{Kind::rx, Flavour::north_wrap, "RxRotationAcrossNorth"},
                      PropertyCase{Kind::tx, Flavour::typical, "TxRotation"},
                      PropertyCase{Kind::tx, Flavour::fov_edge, "TxRotationAtBeamEdge"},
                      PropertyCase{Kind::tx, Flavour::tiny_rotation, "TxTinyRotation"},
                      PropertyCase{Kind::tx, Flavour::north_wrap, "TxRotationAcrossNorth"},
                      PropertyCase{Kind::both, Flavour::typical, "BothRotate"},
                      PropertyCase{Kind::both, Flavour::fov_edge, "BothRotateAtEdges"},
                      PropertyCase{Kind::both, Flavour::north_wrap, "BothRotateAcrossNorth"},
                      PropertyCase{Kind::range, Flavour::typical, "RangeChange"},
                      PropertyCase{Kind::range, Flavour::fov_edge, "RangeChangeAtEdges"},
                      PropertyCase{Kind::range, Flavour::north_wrap, "RangeChangeAcrossNorth"}),
    [](const auto& info) { return std::string(info.param.name); });

// ---- The seed's printed formulas, to show the tests would catch them ----

TEST(TwoSampleSeedErrata, TxRotationIsExactForOrdersOtherThanTwoWhereTheSquareRootFormFails) {
  // Seed 000 Eq. 28 writes tan(phi1) = (r^(-1/2) - cos e) / sin e: only right for m = 2.
  for (double m : {1.0, 4.7}) {
    const Channel ch = Channel::from_constants(1e-4, m, 0.0, deg_to_rad(80.0));
    const double b = 0.3, range = 5.0;
    TwoSampleMeasurement meas;
    meas.pd_yaw1 = meas.pd_yaw2 = b - 0.2;
    meas.led_yaw1 = b + kPi - 0.25;
    meas.led_yaw2 = b + kPi + 0.35;
    meas.rss1_w = *ch.received_power(range, link_angles(b, meas.led_yaw1, meas.pd_yaw1));
    meas.rss2_w = *ch.received_power(range, link_angles(b, meas.led_yaw2, meas.pd_yaw2));
    const auto s = TwoSampleSolver(ch).solve(meas);
    ASSERT_EQ(s.status, SolveStatus::ok);
    EXPECT_LE(best_error(s, range * Eigen::Vector2d(std::cos(b), std::sin(b))), kNoiselessTolM);
    // The printed square-root form gives another irradiance angle.
    const double r = meas.rss1_w / meas.rss2_w, e = meas.led_yaw2 - meas.led_yaw1;
    const double phi_printed = std::atan((1.0 / std::sqrt(r) - std::cos(e)) / std::sin(e));
    EXPECT_GT(std::abs(phi_printed - 0.25), deg_to_rad(1.0)) << "m = " << m;
  }
}

TEST(TwoSampleSeedErrata, RangeChangeUsesTheFirstReadingWhereEq20PrintsTheTransmitPower) {
  const Channel ch = Channel::from_constants(1e-4, 2.0, 1e-9, deg_to_rad(70.0));
  const double b = -1.0, d1 = 8.0, d2 = 6.5;
  TwoSampleMeasurement meas;
  meas.pd_yaw1 = meas.pd_yaw2 = b + 0.1;
  meas.led_yaw1 = meas.led_yaw2 = b + kPi + 0.2;
  const auto a = link_angles(b, meas.led_yaw1, meas.pd_yaw1);
  meas.rss1_w = *ch.received_power(d1, a);
  meas.rss2_w = *ch.received_power(d2, a);
  meas.range_change_m = d2 - d1;
  const auto s = TwoSampleSolver(ch).solve(meas);
  ASSERT_EQ(s.status, SolveStatus::ok);
  ASSERT_EQ(s.candidates.size(), 2u) << "two mirror solutions off the optical axes";
  EXPECT_NEAR(s.candidates[0].range_m, d2, kNoiselessTolM);
  EXPECT_LE(best_error(s, d2 * Eigen::Vector2d(std::cos(b), std::sin(b))), kNoiselessTolM);
  // The printed Eq. 20, d2 = eps / (1 - sqrt(P2 / Pt)) with Pt = 1 W, is nowhere near.
  const double printed = *meas.range_change_m / (1.0 - std::sqrt(meas.rss2_w / 1.0));
  EXPECT_GT(std::abs(printed - d2), 1.0);
}

// ---- The range change's edge ----

// Relative distance from the edge on each side: there ln g(b_max) - ln(q2 d2^2 / K) is
// -2 ln(1 -+ u) = +-2e-9, six orders above the rounding of the log-gain (~1e-15 of terms of
// order 10), so the solver's root count must flip exactly across it.
constexpr double kEdgeMargin = 1e-9;

TEST(TwoSampleRangeChangeEdge, MaxRangeChangeIsWhereTheMirrorPairMerges) {
  TwoSampleSolver::Options wide;  // no range filter: the edge is the gain's alone
  wide.min_range_m = 0.0;
  wide.max_range_m = std::numeric_limits<double>::infinity();
  for (Flavour flavour : {Flavour::typical, Flavour::fov_edge, Flavour::north_wrap}) {
    Generator gen(2000 + static_cast<int>(flavour));
    for (int i = 0; i < kDrawsPerCase; ++i) {
      const Draw d = gen.draw(Kind::range, flavour, i);
      const TwoSampleSolver solver(d.channel, wide);
      const std::optional<double> edge = solver.max_range_change(d.meas);
      ASSERT_TRUE(edge) << "draw " << i;
      const double truth_eps = *d.meas.range_change_m;
      // The truth has a solution, so it lies inside the edge, on its side.
      ASSERT_GT(truth_eps * *edge, 0.0) << "draw " << i;
      ASSERT_LE(std::abs(truth_eps), std::abs(*edge) * (1.0 + kEdgeMargin)) << "draw " << i;
      TwoSampleMeasurement m = d.meas;
      m.range_change_m = *edge * (1.0 - kEdgeMargin);
      const TwoSampleSolution inside = solver.solve_range_change(m);
      ASSERT_GE(inside.roots_before_filters, 1) << "draw " << i << ": " << inside.message;
      m.range_change_m = *edge * (1.0 + kEdgeMargin);
      const TwoSampleSolution outside = solver.solve_range_change(m);
      ASSERT_EQ(outside.roots_before_filters, 0) << "draw " << i;
      ASSERT_EQ(outside.status, SolveStatus::no_solution) << "draw " << i;
    }
  }
}

TEST(TwoSampleRangeChangeEdge, ReadingsThatNoRangeChangeFitsHaveNoEdge) {
  const Channel ch = Channel::from_constants(1e-4, 2.0, 1e-9, deg_to_rad(70.0));
  TwoSampleMeasurement meas;
  meas.pd_yaw1 = meas.pd_yaw2 = 0.1;
  meas.led_yaw1 = meas.led_yaw2 = kPi + 0.2;
  meas.rss1_w = *ch.received_power(8.0, link_angles(0.0, meas.led_yaw1, meas.pd_yaw1));
  meas.rss2_w = *ch.received_power(6.5, link_angles(0.0, meas.led_yaw2, meas.pd_yaw2));
  const TwoSampleSolver solver(ch);
  ASSERT_TRUE(solver.max_range_change(meas));
  EXPECT_LT(*solver.max_range_change(meas), 0.0) << "brighter: approaching, a negative range change";
  TwoSampleMeasurement equal = meas;
  equal.rss2_w = equal.rss1_w;
  EXPECT_FALSE(solver.max_range_change(equal)) << "equal readings: the range change is invisible";
  TwoSampleMeasurement dark = meas;
  dark.rss1_w = 1e-9;  // at the noise offset
  EXPECT_FALSE(solver.max_range_change(dark));
  TwoSampleMeasurement nan = meas;
  nan.pd_yaw2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(solver.max_range_change(nan));
  TwoSampleMeasurement facing_away = meas;
  facing_away.led_yaw2 = facing_away.pd_yaw2;  // the LED faces the way the photodiode looks
  EXPECT_FALSE(solver.max_range_change(facing_away)) << "no bearing faces both";
}

TEST(TwoSampleRangeChangeEdge, ASharedGeometryGivesEveryRangeChangeTheAnswerOfASolveAlone) {
  // A fixed point on eps solves one pair of readings many times: with the geometry passed in,
  // every solve and edge must equal the solve alone bit for bit, and a geometry of other yaws
  // must not leak into another measurement's answer.
  Generator gen(2100);
  for (int i = 0; i < kDrawsPerCase; ++i) {
    const Draw d = gen.draw(Kind::range, Flavour::typical, i);
    const TwoSampleSolver solver(d.channel);
    const TwoSampleSolver::RangeChangeGeometry geometry = solver.range_change_geometry(d.meas);
    TwoSampleMeasurement other = d.meas;
    other.pd_yaw2 += 0.3;
    const TwoSampleSolver::RangeChangeGeometry foreign = solver.range_change_geometry(other);
    ASSERT_EQ(solver.max_range_change(d.meas, geometry), solver.max_range_change(d.meas)) << "draw " << i;
    ASSERT_EQ(solver.max_range_change(d.meas, foreign), solver.max_range_change(d.meas)) << "draw " << i;
    for (const double scale : {0.5, 0.9, 1.0, 1.1, 2.0}) {
      TwoSampleMeasurement m = d.meas;
      m.range_change_m = *d.meas.range_change_m * scale;
      const TwoSampleSolution alone = solver.solve_range_change(m);
      for (const auto* g : {&geometry, &foreign}) {
        const TwoSampleSolution shared = solver.solve_range_change(m, *g);
        ASSERT_EQ(shared.status, alone.status) << "draw " << i << " scale " << scale;
        ASSERT_EQ(shared.candidates.size(), alone.candidates.size()) << "draw " << i << " scale " << scale;
        for (std::size_t c = 0; c < alone.candidates.size(); ++c)
          ASSERT_EQ(shared.candidates[c].position, alone.candidates[c].position) << "draw " << i << " scale " << scale;
      }
    }
  }
}

// ---- Degenerate and invalid inputs are statuses ----

struct Fixed {
  Channel ch = Channel::from_constants(1e-4, 1.0, 1e-9, deg_to_rad(70.0));
  TwoSampleMeasurement meas;
  Fixed() {
    meas.pd_yaw1 = 0.1;
    meas.pd_yaw2 = 0.4;
    meas.led_yaw1 = meas.led_yaw2 = kPi;
    meas.rss1_w = *ch.received_power(3.0, link_angles(0.0, meas.led_yaw1, meas.pd_yaw1));
    meas.rss2_w = *ch.received_power(3.0, link_angles(0.0, meas.led_yaw2, meas.pd_yaw2));
  }
};

TEST(TwoSampleDegenerate, NoRotationAndNoRangeChangeIsDegenerate) {
  Fixed f;
  f.meas.pd_yaw2 = f.meas.pd_yaw1;
  const auto s = TwoSampleSolver(f.ch).solve(f.meas);
  EXPECT_EQ(s.status, SolveStatus::degenerate);
  EXPECT_TRUE(s.candidates.empty());
  f.meas.range_change_m = 0.0;
  EXPECT_EQ(TwoSampleSolver(f.ch).solve(f.meas).status, SolveStatus::degenerate);
}

TEST(TwoSampleDegenerate, RotationBelowTheThresholdCountsAsNoRotation) {
  Fixed f;
  f.meas.pd_yaw2 = f.meas.pd_yaw1 + 0.5e-3;
  EXPECT_EQ(TwoSampleSolver(f.ch).solve(f.meas).status, SolveStatus::degenerate);
  // Called directly, the closed form still answers (and is right to the tiny-rotation tolerance).
  f.meas.rss2_w = *f.ch.received_power(3.0, link_angles(0.0, f.meas.led_yaw2, f.meas.pd_yaw2));
  const auto s = TwoSampleSolver(f.ch).solve_rx_rotation(f.meas);
  ASSERT_EQ(s.status, SolveStatus::ok);
  EXPECT_LE(best_error(s, Eigen::Vector2d(3.0, 0.0)), 3.0 * 1e-6);
}

TEST(TwoSampleDegenerate, RssAtOrBelowTheNoiseOffsetIsDegenerate) {
  Fixed f;
  f.meas.rss2_w = f.ch.noise_w();
  EXPECT_EQ(TwoSampleSolver(f.ch).solve(f.meas).status, SolveStatus::degenerate);
  f.meas.rss2_w = 0.0;
  EXPECT_EQ(TwoSampleSolver(f.ch).solve(f.meas).status, SolveStatus::degenerate);
}

TEST(TwoSampleDegenerate, HalfTurnRotationIsDegenerateNotADivisionByZero) {
  Fixed f;
  f.meas.pd_yaw2 = f.meas.pd_yaw1 + kPi;
  EXPECT_EQ(TwoSampleSolver(f.ch).solve_rx_rotation(f.meas).status, SolveStatus::degenerate);
}

TEST(TwoSampleDegenerate, NonFiniteInputsAreInvalid) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    Fixed f;
    f.meas.rss1_w = bad;
    EXPECT_EQ(TwoSampleSolver(f.ch).solve(f.meas).status, SolveStatus::invalid);
    Fixed g;
    g.meas.led_yaw2 = bad;
    EXPECT_EQ(TwoSampleSolver(g.ch).solve(g.meas).status, SolveStatus::invalid);
    EXPECT_EQ(TwoSampleSolver(g.ch).solve_both_rotation(g.meas).status, SolveStatus::invalid);
  }
}

TEST(TwoSampleDegenerate, RangeAndOrientationChangingTogetherIsNotATwoSampleCase) {
  Fixed f;
  f.meas.range_change_m = 0.5;
  EXPECT_EQ(TwoSampleSolver(f.ch).solve(f.meas).status, SolveStatus::degenerate);
}

TEST(TwoSampleDegenerate, RssIncreaseWithARangeIncreaseHasNoSolution) {
  Fixed f;
  f.meas.pd_yaw2 = f.meas.pd_yaw1;
  f.meas.rss2_w = f.meas.rss1_w * 1.5;  // brighter ...
  f.meas.range_change_m = 0.5;          // ... while moving away
  EXPECT_EQ(TwoSampleSolver(f.ch).solve(f.meas).status, SolveStatus::no_solution);
}

TEST(TwoSampleSolverOptions, InvalidOptionsThrowAtConstruction) {
  const Channel ch = Channel::from_constants(1e-4, 1.0, 0.0, 1.0);
  TwoSampleSolver::Options o;
  o.scan_intervals = 1;
  EXPECT_THROW(TwoSampleSolver(ch, o), std::invalid_argument);
  o = {};
  o.min_range_m = -1.0;
  EXPECT_THROW(TwoSampleSolver(ch, o), std::invalid_argument);
  o = {};
  o.rotation_threshold_rad = std::nan("");
  EXPECT_THROW(TwoSampleSolver(ch, o), std::invalid_argument);
}

TEST(TwoSampleSolverOptions, WithoutPhysicalFiltersBothRotationKeepsAtLeastTheFilteredRoots) {
  Generator gen(77);
  TwoSampleSolver::Options raw;
  raw.physical_filters = false;
  for (int i = 0; i < 500; ++i) {
    const Draw d = gen.draw(Kind::both, Flavour::typical, i);
    const auto filtered = TwoSampleSolver(d.channel).solve(d.meas);
    const auto unfiltered = TwoSampleSolver(d.channel, raw).solve_both_rotation(d.meas);
    ASSERT_GE(unfiltered.candidates.size(), filtered.candidates.size()) << i;
    EXPECT_LE(best_error(unfiltered, d.truth), kNoiselessTolM) << i;
  }
}

}  // namespace
}  // namespace v2vlp

namespace v2vlp {
namespace {
// The default scan (with its dip search between samples) must find every root a 64x finer scan
// finds, filtered and unfiltered: two close roots are the case a coarse scan could miss.
TEST(TwoSampleSolverOptions, DefaultScanFindsTheSameRootsAsAFineScan) {
  Generator gen(4242);
  TwoSampleSolver::Options fine;
  fine.scan_intervals = 64 * TwoSampleSolver::Options{}.scan_intervals;
  TwoSampleSolver::Options raw, raw_fine = fine;
  raw.physical_filters = raw_fine.physical_filters = false;
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const Draw d = gen.draw(Kind::both, Flavour::typical, i);
    for (const auto& [coarse_o, fine_o] : {std::pair{TwoSampleSolver::Options{}, fine}, std::pair{raw, raw_fine}}) {
      const auto a = TwoSampleSolver(d.channel, coarse_o).solve_both_rotation(d.meas);
      const auto b = TwoSampleSolver(d.channel, fine_o).solve_both_rotation(d.meas);
      if (a.roots_before_filters != b.roots_before_filters || a.candidates.size() != b.candidates.size()) {
        ++differ;
        ADD_FAILURE() << "draw " << i << " filters=" << coarse_o.physical_filters << ": coarse " << a.roots_before_filters
                      << " roots " << a.candidates.size() << " candidates, fine " << b.roots_before_filters << " roots "
                      << b.candidates.size() << " candidates";
        continue;
      }
      // Filtered (what users get): the same positions. Unfiltered, only the count is compared:
      // its extra roots sit near dark points (a cosine ~ 0, ranges of millimetres), where a root
      // is located only to ~sqrt(eps) and means nothing physically.
      if (coarse_o.physical_filters) {
        for (const auto& cb : b.candidates) EXPECT_LE(best_error(a, cb.position), kNoiselessTolM) << i;
      }
    }
  }
  EXPECT_EQ(differ, 0);
}
// Found by fuzz/two_sample_fuzz: with max_range_m = infinity ("no limit") or without the physical
// filters, a subnormal reading made K g / (P - N) overflow and an infinite range came out as an ok
// candidate. A reading that weak carries no position: no candidate, never an infinite one.
TEST(TwoSampleSolver, AReadingSoWeakThatTheRangeOverflowsGivesNoCandidateEvenWithoutARangeLimit) {
  const Channel channel = Channel::from_constants(1e300, 1.0, 0.0, kPi / 2.0);
  TwoSampleSolver::Options unlimited;
  unlimited.max_range_m = std::numeric_limits<double>::infinity();
  TwoSampleSolver::Options unfiltered;
  unfiltered.physical_filters = false;
  constexpr double kSubnormal = 5e-324;
  // The photodiode turns by 0.2 rad and sees the same (subnormal) reading: the closed form puts the
  // LED 0.1 rad off its first boresight, facing it; only the range is out of reach.
  TwoSampleMeasurement rx{0.1 + kPi, 0.0, kSubnormal, 0.1 + kPi, 0.2, kSubnormal, std::nullopt};
  TwoSampleMeasurement both = rx;
  both.led_yaw2 += 0.05;
  for (const auto& options : {unlimited, unfiltered}) {
    const TwoSampleSolver solver(channel, options);
    for (const TwoSampleSolution& sol : {solver.solve_rx_rotation(rx), solver.solve_both_rotation(both), solver.solve(rx)}) {
      for (const auto& c : sol.candidates) EXPECT_TRUE(std::isfinite(c.range_m) && c.position.allFinite()) << c.range_m;
      EXPECT_TRUE(sol.status != SolveStatus::ok || !sol.candidates.empty());
    }
    EXPECT_NE(solver.solve_rx_rotation(rx).status, SolveStatus::ok);
  }
}

}  // namespace
}  // namespace v2vlp

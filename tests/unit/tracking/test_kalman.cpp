// The paper's Kalman filter (sec. III.D, eq. 7–12) against hand-computed steps.
#include <skytrack/tracking/detail/kalman.hpp>

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace skytrack::tracking::detail {
namespace {

TEST(Kalman, ProcessNoiseIsThePapersQ) {
  // dt = 1, σ = 0.4: a = 0.4 + 0.4/3, b = 0.2, velocity terms dt·σ = 0.4 (eq. 8–10).
  const Eigen::Matrix4d Q = KalmanFilter::process_noise(1.0, 0.4);
  Eigen::Matrix4d expected;
  expected << 0.4 + 0.4 / 3.0, 0, 0.2, 0,  //
      0, 0.4 + 0.4 / 3.0, 0, 0.2,          //
      0.2, 0, 0.4, 0,                      //
      0, 0.2, 0, 0.4;
  EXPECT_TRUE(Q.isApprox(expected, 1e-12)) << Q;
  // dt = 2: a = 0.8 + 8·0.4/3, b = 0.5·4·0.4 = 0.8, dt·σ = 0.8.
  const Eigen::Matrix4d Q2 = KalmanFilter::process_noise(2.0, 0.4);
  EXPECT_NEAR(Q2(0, 0), 0.8 + 3.2 / 3.0, 1e-12);
  EXPECT_NEAR(Q2(0, 2), 0.8, 1e-12);
  EXPECT_NEAR(Q2(2, 2), 0.8, 1e-12);
  EXPECT_EQ(Q2(0, 1), 0.0);
}

TEST(Kalman, TransitionIsEq7) {
  const Eigen::Matrix4d A = KalmanFilter::transition(0.5);
  Eigen::Matrix4d expected;
  expected << 1, 0, 0.5, 0, 0, 1, 0, 0.5, 0, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_EQ(A, expected);
}

TEST(Kalman, PredictStepByHand) {
  KalmanFilter kf({.sigma = 0.4, .measurement_var = 1.0, .initial_position_var = 1.0, .initial_velocity_var = 4.0});
  kf.reset({10.0, 20.0});
  EXPECT_TRUE(kf.update({12.0, 20.0}).accepted);
  // P0 = diag(1,1,4,4) has no position-velocity correlation, so the update moves only the position:
  // K = P Hᵀ (P_pos + 1)⁻¹ = 1/2 on position → x = 11.
  EXPECT_NEAR(kf.x()(0), 11.0, 1e-12);
  EXPECT_NEAR(kf.x()(2), 0.0, 1e-12);
  EXPECT_NEAR(kf.P()(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(kf.P()(2, 2), 4.0, 1e-12);
  ASSERT_TRUE(kf.predict(1.0));
  // P⁻ = A P Aᵀ + Q: P_xx = 0.5 + 4 + 0.5333 = 5.0333, P_xv = 4 + 0.2 = 4.2, P_vv = 4.4.
  EXPECT_NEAR(kf.P()(0, 0), 0.5 + 4.0 + 0.4 + 0.4 / 3.0, 1e-12);
  EXPECT_NEAR(kf.P()(0, 2), 4.2, 1e-12);
  EXPECT_NEAR(kf.P()(2, 2), 4.4, 1e-12);
  EXPECT_NEAR(kf.x()(0), 11.0, 1e-12);
}

TEST(Kalman, UpdateStepByHand) {
  KalmanFilter kf({.sigma = 0.4, .measurement_var = 1.0, .initial_position_var = 1.0, .initial_velocity_var = 4.0});
  kf.reset({0.0, 0.0});
  ASSERT_TRUE(kf.predict(1.0));
  // P⁻ position block p = 1 + 4 + a (a = 0.5333), cross c = 4 + 0.2, velocity v = 4 + 0.4.
  const double p = 5.0 + 0.4 + 0.4 / 3.0;
  const double c = 4.2;
  const double v = 4.4;
  const KalmanUpdate u = kf.update({3.0, -1.0});
  ASSERT_TRUE(u.accepted);
  EXPECT_NEAR(u.innovation.x(), 3.0, 1e-12);
  EXPECT_NEAR(u.S(0, 0), p + 1.0, 1e-12);
  EXPECT_NEAR(u.mahalanobis2, (9.0 + 1.0) / (p + 1.0), 1e-12);
  // K = [p; c] / (p + 1) per axis.
  EXPECT_NEAR(kf.x()(0), 3.0 * p / (p + 1.0), 1e-12);
  EXPECT_NEAR(kf.x()(2), 3.0 * c / (p + 1.0), 1e-12);
  EXPECT_NEAR(kf.x()(1), -1.0 * p / (p + 1.0), 1e-12);
  EXPECT_NEAR(kf.P()(0, 0), p - p * p / (p + 1.0), 1e-12);
  EXPECT_NEAR(kf.P()(0, 2), c - p * c / (p + 1.0), 1e-12);
  EXPECT_NEAR(kf.P()(2, 2), v - c * c / (p + 1.0), 1e-12);
}

TEST(Kalman, GateRejectsAnOutlierAndLeavesTheStateAlone) {
  KalmanFilter kf;
  kf.reset({100.0, 100.0});
  ASSERT_TRUE(kf.predict(1.0));
  const Eigen::Vector4d before = kf.x();
  const KalmanUpdate far = kf.update({160.0, 100.0}, 16.0);
  EXPECT_FALSE(far.accepted);
  EXPECT_GT(far.mahalanobis2, 16.0);
  EXPECT_EQ(kf.x(), before);
  EXPECT_TRUE(kf.update({101.0, 100.0}, 16.0).accepted);
}

TEST(Kalman, NaNNeverEntersTheFilter) {
  KalmanFilter kf;
  kf.reset({1.0, 2.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(kf.predict(nan));
  EXPECT_FALSE(kf.predict(-1.0));
  EXPECT_FALSE(kf.update({nan, 0.0}).accepted);
  EXPECT_FALSE(kf.shift({0.0, std::numeric_limits<double>::infinity()}));
  EXPECT_TRUE(kf.x().allFinite());
  EXPECT_TRUE(kf.P().allFinite());
}

// Without measurements the predicted position variance grows every step (the paper's growing window),
// roughly cubically in the number of steps.
TEST(Kalman, CovarianceGrowsWithMisses) {
  KalmanFilter kf;
  kf.reset({0.0, 0.0});
  double last = kf.P()(0, 0);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(kf.predict(1.0));
    EXPECT_GT(kf.P()(0, 0), last);
    last = kf.P()(0, 0);
  }
  EXPECT_GT(std::sqrt(last), 30.0);  // 3σ ≈ 100 px after 20 misses (tracker-anchors.md: 110 px)
}

}  // namespace
}  // namespace skytrack::tracking::detail

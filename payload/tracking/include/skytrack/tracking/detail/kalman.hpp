#pragma once
// Constant-velocity Kalman filter of the paper (sec. III.D), plain math, no I/O.
//
//   state  x = (x, y, vx, vy)ᵀ      px, px per time unit
//   predict:  x⁻ = A x,  P⁻ = A P Aᵀ + Q                       A eq. 7, Q eq. 8–10 (σ1..σ4 = σ)
//     A = [1 0 dt 0; 0 1 0 dt; 0 0 1 0; 0 0 0 1]
//     Q = [a 0 b 0; 0 a 0 b; b 0 dt·σ 0; 0 b 0 dt·σ],  a = dt·σ + dt³·σ/3,  b = dt²·σ/2
//   update:   y = z − H x⁻,  S = H P⁻ Hᵀ + R,  K = P⁻ Hᵀ S⁻¹,  x = x⁻ + K y,  P = (I − K H) P⁻
//     H = [I₂ 0] (eq. 11), R = r·I₂ (eq. 12: r = 1)
//   gating:   d² = yᵀ S⁻¹ y; with a gate g > 0 a measurement with d² > g is rejected (state unchanged).
// Non-finite dt or z are refused: NaN never enters the state.
#include <Eigen/Core>

namespace skytrack::tracking::detail {

struct KalmanUpdate {
  bool accepted = false;   // false: rejected by the gate or non-finite input; state unchanged
  Eigen::Vector2d innovation = Eigen::Vector2d::Zero();  // y = z − H x⁻
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();       // innovation covariance
  double mahalanobis2 = 0.0;                             // yᵀ S⁻¹ y
};

struct KalmanConfig {
  double sigma = 0.4;                 // σ of eq. 8–10
  double measurement_var = 1.0;       // r of R = r·I
  double initial_position_var = 1.0;  // P0 position block, px²
  double initial_velocity_var = 4.0;  // P0 velocity block, (px per time unit)²
};

class KalmanFilter {
 public:
  using Config = KalmanConfig;
  explicit KalmanFilter(Config config = {});

  void reset(const Eigen::Vector2d& position);  // velocity 0, P = P0
  // Returns false (and changes nothing) for a non-finite or negative dt.
  bool predict(double dt);
  // d² = yᵀ S⁻¹ y of a measurement, without applying it (+inf for non-finite z).
  [[nodiscard]] double mahalanobis2(const Eigen::Vector2d& z) const;
  // gate_chi2 ≤ 0: no gate.
  KalmanUpdate update(const Eigen::Vector2d& z, double gate_chi2 = 0.0);
  // Shift the state's position (ego-motion); refuses non-finite input.
  bool shift(const Eigen::Vector2d& delta);
  // Velocity 0 and certain (its covariance rows zeroed): predictions stay at the position, whose
  // covariance still grows by Q. For a target that is lost, whose last velocity nothing confirms.
  void stop();

  [[nodiscard]] static Eigen::Matrix4d transition(double dt);           // A, eq. 7
  [[nodiscard]] static Eigen::Matrix4d process_noise(double dt, double sigma);  // Q, eq. 8–10

  [[nodiscard]] const Eigen::Vector4d& x() const { return x_; }
  [[nodiscard]] const Eigen::Matrix4d& P() const { return P_; }
  [[nodiscard]] Eigen::Vector2d position() const { return x_.head<2>(); }
  [[nodiscard]] const Config& config() const { return config_; }

 private:
  Config config_;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
};

}  // namespace skytrack::tracking::detail

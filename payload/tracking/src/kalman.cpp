#include <skytrack/tracking/detail/kalman.hpp>

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace skytrack::tracking::detail {

KalmanFilter::KalmanFilter(Config config) : config_(config) { reset(Eigen::Vector2d::Zero()); }

void KalmanFilter::reset(const Eigen::Vector2d& position) {
  x_ << position.x(), position.y(), 0.0, 0.0;
  P_.setZero();
  P_(0, 0) = P_(1, 1) = config_.initial_position_var;
  P_(2, 2) = P_(3, 3) = config_.initial_velocity_var;
}

Eigen::Matrix4d KalmanFilter::transition(double dt) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
  A(0, 2) = dt;
  A(1, 3) = dt;
  return A;
}

Eigen::Matrix4d KalmanFilter::process_noise(double dt, double sigma) {
  const double a = dt * sigma + dt * dt * dt * sigma / 3.0;  // eq. 9
  const double b = 0.5 * dt * dt * sigma;                    // eq. 10
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();               // eq. 8
  Q(0, 0) = Q(1, 1) = a;
  Q(2, 2) = Q(3, 3) = dt * sigma;
  Q(0, 2) = Q(2, 0) = b;
  Q(1, 3) = Q(3, 1) = b;
  return Q;
}

bool KalmanFilter::predict(double dt) {
  if (!std::isfinite(dt) || dt < 0.0) return false;
  const Eigen::Matrix4d A = transition(dt);
  x_ = A * x_;
  P_ = A * P_ * A.transpose() + process_noise(dt, config_.sigma);
  return true;
}

double KalmanFilter::mahalanobis2(const Eigen::Vector2d& z) const {
  if (!z.allFinite()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d y = z - x_.head<2>();
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + config_.measurement_var * Eigen::Matrix2d::Identity();
  return y.dot(S.inverse() * y);
}

KalmanUpdate KalmanFilter::update(const Eigen::Vector2d& z, double gate_chi2) {
  KalmanUpdate out;
  if (!z.allFinite()) return out;
  out.innovation = z - x_.head<2>();
  out.S = P_.topLeftCorner<2, 2>() + config_.measurement_var * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d S_inv = out.S.inverse();
  out.mahalanobis2 = out.innovation.dot(S_inv * out.innovation);
  if (gate_chi2 > 0.0 && out.mahalanobis2 > gate_chi2) return out;
  const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S_inv;  // P Hᵀ S⁻¹ (H selects the position)
  x_ += K * out.innovation;
  Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
  IKH.leftCols<2>() -= K;
  P_ = IKH * P_;
  P_ = 0.5 * (P_ + P_.transpose());  // keep it symmetric against rounding
  out.accepted = true;
  return out;
}

bool KalmanFilter::shift(const Eigen::Vector2d& delta) {
  if (!delta.allFinite()) return false;
  x_.head<2>() += delta;
  return true;
}

void KalmanFilter::stop() {
  x_(2) = x_(3) = 0.0;
  P_.block<2, 4>(2, 0).setZero();
  P_.block<4, 2>(0, 2).setZero();
}

}  // namespace skytrack::tracking::detail

// SlidingAdaptiveLaw (sliding_laws.hpp): the update of
// puma_control/controllers/sliding_adaptive.py and the Slotine-Li regressor of
// slotine_li_regressor.py (polarisation of Pinocchio's joint-torque regressor), statement by
// statement.

#include <cmath>
#include <stdexcept>

#include "sliding_laws.hpp"

namespace puma_native {

namespace {

// The diagonal of `matrix` if every off-diagonal entry is zero (controllers/base.py
// diagonal_of), else an empty vector.
bool diagonal_of(const Matrix& matrix, Vector& diagonal) {
  Matrix off = matrix;
  off.diagonal().setZero();
  if ((off.array() != 0.0).any()) return false;
  diagonal = matrix.diagonal();
  return true;
}

}  // namespace

SlidingAdaptiveLaw::SlidingAdaptiveLaw(Plant& model, const Array& q_d, const Array& v_d, const Array& a_d,
                                       const Array& k, const Array& lam, const Array& adaptation_gain,
                                       const std::vector<int>& columns, const Array& initial_estimate,
                                       bool two_call)
    : JointSpaceLaw(model, q_d, v_d, a_d), two_call_(two_call), columns_(columns) {
  const py::ssize_t standard = 10 * static_cast<py::ssize_t>(model.njoints() - 1);
  const py::ssize_t size = columns.empty() ? standard : static_cast<py::ssize_t>(columns.size());
  for (int column : columns) {
    if (column < 0 || column >= standard) throw std::invalid_argument("a base column is not a standard parameter");
  }
  k_ = square_of(k, nv_, "k");
  lam_ = square_of(lam, nv_, "lam");
  gain_ = square_of(adaptation_gain, size, "adaptation_gain");
  k_diagonal_ = diagonal_of(k_, k_d_);
  lam_diagonal_ = diagonal_of(lam_, lam_d_);
  gain_diagonal_ = diagonal_of(gain_, gain_d_);
  initial_ = ConstVectorMap(checked(initial_estimate, size, "initial_estimate"), size);
  estimate_ = initial_;
  s_ = v_r_ = a_r_ = zeros_ = Vector::Zero(nv_);
  gradient_ = Vector::Zero(size);
  y_full_ = Matrix::Zero(nv_, standard);
  y_ = Matrix::Zero(nv_, size);
}

void SlidingAdaptiveLaw::sliding(py::ssize_t m, const ConstRef& q, const ConstRef& v) {
  track(m, q, v);
  const auto v_d = v_d_.row(m).transpose();
  const auto a_d = a_d_.row(m).transpose();
  if (lam_diagonal_) {
    v_r_ = v_d - lam_d_.cwiseProduct(error_);
    a_r_ = a_d - lam_d_.cwiseProduct(error_rate_);
  } else {
    v_r_ = v_d - lam_ * error_;
    a_r_ = a_d - lam_ * error_rate_;
  }
  s_ = v - v_r_;
}

void SlidingAdaptiveLaw::regressor(const ConstRef& q, const ConstRef& v) {
  if (two_call_) {  // 5/4 Y(q, (v + v_r)/sqrt 5, 4/5 a_r) - 1/4 Y(q, v - v_r, 0)
    w_ = (v + v_r_) / std::sqrt(5.0);
    a_ = 0.8 * a_r_;
    joint_torque_regressor(model_, q, w_, a_, y_full_);
    y_full_ *= 1.25;
    w_ = v - v_r_;
    joint_torque_regressor(model_, q, w_, zeros_, call_);
    y_full_ -= 0.25 * call_;
  } else {  // (Y(q, v + v_r, 0) - Y(q, v - v_r, 0)) / 4 + Y(q, 0, a_r)
    w_ = v + v_r_;
    joint_torque_regressor(model_, q, w_, zeros_, y_full_);
    w_ = v - v_r_;
    joint_torque_regressor(model_, q, w_, zeros_, call_);
    y_full_ -= call_;
    y_full_ *= 0.25;
    joint_torque_regressor(model_, q, zeros_, a_r_, call_);
    y_full_ += call_;
  }
  if (columns_.empty()) {
    y_ = y_full_;
  } else {
    for (std::size_t c = 0; c < columns_.size(); ++c) y_.col(static_cast<Eigen::Index>(c)) = y_full_.col(columns_[c]);
  }
}

void SlidingAdaptiveLaw::reset(double t0, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d&) {
  estimate_ = initial_;
  start(t0);
  sliding(0, q, v);  // the first prepared instant is the run's start
}

void SlidingAdaptiveLaw::update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v,
                                const Eigen::Vector3d& force, Eigen::Ref<Vector> tau, double* telemetry) {
  const double dt = advance(t, q, v, force);
  sliding(m, q, v);
  regressor(q, v);
  if (dt > 0.0) {
    gradient_.noalias() = y_.transpose() * s_;  // Y_SL^T s
    if (gain_diagonal_) {
      gradient_ = gradient_.cwiseProduct(gain_d_);
      gradient_ *= dt;
      estimate_ -= gradient_;
    } else {
      estimate_ -= dt * (gain_ * gradient_);
    }
  }
  tau.noalias() = y_ * estimate_;
  if (k_diagonal_) {
    tau -= k_d_.cwiseProduct(s_);
  } else {
    tau -= k_ * s_;
  }
  const int n = nv_;
  VectorMap(telemetry, n) = desired_;
  VectorMap(telemetry + n, n) = error_;
  VectorMap(telemetry + 2 * n, n) = s_;
  VectorMap(telemetry + 3 * n, estimate_.size()) = estimate_;
}

}  // namespace puma_native

// SlidingRobustLaw (sliding_laws.hpp): the update of
// puma_control/controllers/sliding_robust.py, statement by statement, and the joint-space
// base it shares with SlidingAdaptiveLaw (controllers/joint_space_base.py).

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sliding_laws.hpp"

namespace puma_native {

Table table_of(const Array& array, py::ssize_t columns, const char* name) {
  if (array.ndim() != 2 || array.shape(1) != columns || array.shape(0) < 1) {
    throw std::invalid_argument(std::string(name) + " must be a (rows, " + std::to_string(columns) + ") table");
  }
  return Eigen::Map<const Table>(array.data(), array.shape(0), columns);
}

Matrix square_of(const Array& array, py::ssize_t size, const char* name) {
  if (array.ndim() != 2 || array.shape(0) != size || array.shape(1) != size) {
    throw std::invalid_argument(std::string(name) + " must be a (" + std::to_string(size) + ", " +
                                std::to_string(size) + ") matrix");
  }
  return Eigen::Map<const Table>(array.data(), size, size);
}

JointSpaceLaw::JointSpaceLaw(Plant& model, const Array& q_d, const Array& v_d, const Array& a_d)
    : model_(model), nv_(model.nv()) {
  q_d_ = table_of(q_d, nv_, "q_d");
  v_d_ = table_of(v_d, nv_, "v_d");
  a_d_ = table_of(a_d, nv_, "a_d");
  if (v_d_.rows() != q_d_.rows() || a_d_.rows() != q_d_.rows()) {
    throw std::invalid_argument("q_d, v_d and a_d must have one row per control instant each");
  }
  desired_ = error_ = error_rate_ = Vector::Zero(nv_);
}

double JointSpaceLaw::advance(double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force) {
  if (!reset_) reset(t, q, v, force);
  const double dt = t - t_prev_;
  if (dt < 0.0) {
    throw std::invalid_argument("update at t = " + std::to_string(t) + " s is before the previous one at " +
                                std::to_string(t_prev_) + " s; call reset() to restart");
  }
  t_prev_ = t;
  return dt;
}

void JointSpaceLaw::track(py::ssize_t m, const ConstRef& q, const ConstRef& v) {
  if (m < 0 || m >= q_d_.rows()) {
    throw std::invalid_argument("control instant " + std::to_string(m) + " is outside the prepared reference (" +
                                std::to_string(q_d_.rows()) + " instants)");
  }
  desired_ = q_d_.row(m).transpose();
  error_ = q - desired_;
  error_rate_ = v - v_d_.row(m).transpose();
}

void ForceBound::evaluate(const ConstRef& q, const Matrix* mass, Vector& out) {
  const int rows = static_cast<int>(d_max.size());
  model->frame_pose_and_jacobian(q, frame, rotation_, position_, jacobian_);
  if (world_axes) {
    box_jacobian_ = jacobian_.topRows(rows);
  } else {  // R^T J, linear rows (and angular rows) in the frame's own axes
    box_jacobian_.resize(rows, jacobian_.cols());
    box_jacobian_.topRows(3) = rotation_.transpose() * jacobian_.topRows(3);
    if (rows == 6) box_jacobian_.bottomRows(3) = rotation_.transpose() * jacobian_.bottomRows(3);
  }
  // H^-1 J^T by LU with partial pivoting, as LAPACK dgesv of model/dense.py.
  const Eigen::PartialPivLU<Matrix> lu(mass != nullptr ? *mass : model->mass_matrix(q));
  per_unit_ = lu.solve(box_jacobian_.transpose());
  out = per_unit_.cwiseAbs() * d_max;
}

SlidingRobustLaw::SlidingRobustLaw(Plant& model, const Array& q_d, const Array& v_d, const Array& a_d,
                                   const Array& lam, const Array& eta, bool sign_switching, bool bound_at_desired,
                                   bool matrices, const Array& constant_bound, const Array& phi0,
                                   const Array& q_d_reset)
    : JointSpaceLaw(model, q_d, v_d, a_d),
      lam_(model.map(lam, "lam")),
      eta_(model.map(eta, "eta")),
      constant_(model.map(constant_bound, "constant_bound")),
      q_d_reset_(model.map(q_d_reset, "q_d_reset")),
      sign_(sign_switching),
      desired_bound_(bound_at_desired),
      matrices_(matrices) {
  if (phi0.size() != 0) phi0_ = model.map(phi0, "phi0");
  phi_ = Vector::Ones(nv_);
  decay_ = Vector::Ones(nv_);
  s_ = gain_ = bound_now_ = Vector::Zero(nv_);
}

void SlidingRobustLaw::set_force_bound(Plant& bound_model, py::ssize_t joint, const Array& rotation,
                                       const Array& translation, const Array& d_max, bool world_axes,
                                       bool share_mass) {
  if (bound_model.nv() != nv_) throw std::invalid_argument("the bound's model must have the law's nv");
  if (d_max.size() != 3 && d_max.size() != 6) throw std::invalid_argument("d_max must hold 3 or 6 numbers");
  bound_.model = &bound_model;
  bound_.frame = bound_model.frame_on_joint(joint, rotation, translation);
  bound_.d_max = ConstVectorMap(d_max.data(), d_max.size());
  bound_.world_axes = world_axes;
  share_mass_ = share_mass && matrices_ && &bound_model == &model_;
  varying_ = true;
}

void SlidingRobustLaw::bound_at(const ConstRef& q, const Matrix* mass, Vector& out) {
  if (!varying_) {
    out = constant_;
    return;
  }
  bound_.evaluate(q, mass, out);
  for (int j = 0; j < nv_; ++j) {
    if (!std::isfinite(out[j]) || out[j] < 0.0) {
      throw std::invalid_argument("the bound must return finite values >= 0; fix the bound function");
    }
  }
}

void SlidingRobustLaw::reset(double t0, const ConstRef& q, const ConstRef&, const Eigen::Vector3d&) {
  if (phi0_.size() != 0) {
    phi_ = phi0_;
  } else {
    bound_at(desired_bound_ ? ConstRef(q_d_reset_) : q, nullptr, filter_input_);
    phi_ = (filter_input_ + eta_).cwiseQuotient(lam_);
  }
  start(t0);
}

void SlidingRobustLaw::update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v,
                              const Eigen::Vector3d& force, Eigen::Ref<Vector> tau, double* telemetry) {
  const double dt = advance(t, q, v, force);
  track(m, q, v);
  s_ = error_rate_ + lam_.cwiseProduct(error_);

  if (matrices_) mass_ = model_.mass_matrix(q);  // a copy: a bound at q_d below recomputes H
  bound_at(q, share_mass_ ? &mass_ : nullptr, bound_now_);
  if (desired_bound_) {
    bound_at(desired_, nullptr, filter_input_);
    filter_input_ += eta_;
  } else {
    filter_input_ = bound_now_ + eta_;
  }
  if (dt > 0.0) {
    if (dt != decay_dt_) {
      decay_ = (-lam_ * dt).array().exp().matrix();
      decay_dt_ = dt;
    }
    phi_ = (decay_.array() * phi_.array() + (1.0 - decay_.array()) * (filter_input_.array() / lam_.array())).matrix();
  }
  if (!sign_) {
    const Vector phi_rate = filter_input_ - lam_.cwiseProduct(phi_);
    gain_ = (bound_now_ + eta_) - phi_rate;
    switch_ = s_.cwiseQuotient(phi_).cwiseMax(-1.0).cwiseMin(1.0);
  } else {
    gain_ = bound_now_ + eta_;
    switch_.resize(nv_);
    for (int j = 0; j < nv_; ++j) {
      const double x = s_[j];
      switch_[j] = std::isnan(x) ? x : static_cast<double>((x > 0.0) - (x < 0.0));
    }
  }
  u_ = (a_d_.row(m).transpose() - lam_.cwiseProduct(error_rate_)) - gain_.cwiseProduct(switch_);
  if (matrices_) {
    tau = mass_ * u_;
    tau += nonlinear_effects(model_, q, v);
  } else {
    tau = model_.rnea(q, v, u_);
  }
  const int n = nv_;
  VectorMap(telemetry, n) = desired_;
  VectorMap(telemetry + n, n) = error_;
  VectorMap(telemetry + 2 * n, n) = s_;
  VectorMap(telemetry + 3 * n, n) = phi_;
  VectorMap(telemetry + 4 * n, n) = gain_;
  VectorMap(telemetry + 5 * n, n) = bound_now_;
}

py::tuple SlidingRobustLaw::state() const {
  return py::make_tuple(copy(phi_), copy(decay_), decay_dt_, t_prev_);
}

}  // namespace puma_native

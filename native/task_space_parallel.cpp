// ParallelForceLaw (task_space_laws.hpp): ParallelForceMotion.update of
// puma_control/controllers/parallel_force.py, in its order. The filter's zero-order-hold step
// (phi, gamma) is the one the Python controller computed (scipy's expm) for the run's control
// period; a time step other than that period is refused, since the Python controller would
// discretise again.

#include <cmath>
#include <stdexcept>
#include <string>

#include "task_space_laws.hpp"

namespace puma_native {

ParallelForceLaw::ParallelForceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation,
                                   const Array& frame_translation, double singular_threshold,
                                   double singular_damping, const Array& p_d, const Array& v_d, const Array& a_d,
                                   const Array& f_d, const Array& hm_inv_d, const Array& hm_inv_k,
                                   const Array& ka_inv, const Array& ka_inv_kv, const Array& phi,
                                   const Array& gamma, double discrete_dt)
    : ForceLaw(plant, frame_joint, frame_rotation, frame_translation, singular_threshold, singular_damping, p_d, v_d,
               a_d, f_d),
      hm_inv_d_(matrix3(hm_inv_d, "hm_inv_d")),
      hm_inv_k_(matrix3(hm_inv_k, "hm_inv_k")),
      ka_inv_(matrix3(ka_inv, "ka_inv")),
      ka_inv_kv_(matrix3(ka_inv_kv, "ka_inv_kv")),
      phi_(Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(checked(phi, 36, "phi"))),
      gamma_(Eigen::Map<const Eigen::Matrix<double, 6, 3, Eigen::RowMajor>>(checked(gamma, 18, "gamma"))),
      discrete_dt_(discrete_dt) {
  reset(0.0, Vector::Zero(nv()), Vector::Zero(nv()), Eigen::Vector3d::Zero());
}

void ParallelForceLaw::reset(double t0, const ConstRef&, const ConstRef&, const Eigen::Vector3d& force) {
  reset_force_law(t0, force);
  filter_.setZero();
  filter_acceleration_.setZero();
  p_reference_.setConstant(not_a_number);
}

void ParallelForceLaw::update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v,
                              const Eigen::Vector3d& force, Eigen::Ref<Vector> tau, double* telemetry) {
  const double dt = begin_update(m, t, force);
  if (dt > 0.0) {
    if (!(std::abs(dt - discrete_dt_) <= 1e-9 * dt)) {
      throw std::invalid_argument("the compiled parallel law advances its filter by the control period " +
                                  std::to_string(discrete_dt_) + " s only, got a step of " + std::to_string(dt) +
                                  " s");
    }
    const Vector6 free = phi_ * filter_, forced = gamma_ * held_error_;
    filter_ = free + forced;
    t_last_ = t;
  }
  const Eigen::Vector3d f_desired = f_d_.row(m).transpose();
  const Eigen::Vector3d f_error = f_desired - force;
  const Eigen::Vector3d p_f = filter_.head<3>(), v_f = filter_.tail<3>();
  const Eigen::Vector3d drive = ka_inv_ * f_error, drag = ka_inv_kv_ * v_f;
  const Eigen::Vector3d a_f = drive - drag;
  const Eigen::Vector3d p_d = p_d_.row(m).transpose();
  const Eigen::Vector3d p_r = p_d + p_f;
  const Eigen::Vector3d v_r = v_d_.row(m).transpose() + v_f;
  const Eigen::Vector3d a_r = a_d_.row(m).transpose() + a_f;

  const TaskSpaceState& ts = task_state(q, v);
  const Eigen::Vector3d p_error = ts.position - p_r;
  const Eigen::Vector3d damper = hm_inv_d_ * (v_r - ts.velocity), spring = hm_inv_k_ * p_error;
  const Eigen::Vector3d u0 = (a_r + damper) - spring;
  const Eigen::Vector3d inertial = ts.inertia * u0;
  const Eigen::Vector3d task_force = ((inertial + ts.coriolis_force) + ts.gravity_force) + force;
  joint_torque(task_force, tau);

  held_error_ = f_error;
  filter_acceleration_ = a_f;
  log_force_law(p_d, p_error, f_desired, force, f_error);
  p_reference_ = p_r;
  double* out = put3(put3(put3(telemetry, p_desired_), p_reference_), p_error_);
  out = put3(put3(put3(out, f_desired_), f_measured_), f_error_);
  out = put3(put3(put3(out, p_f), v_f), a_f);
  out[0] = singular_;
  out[1] = sigma_min_;
}

py::dict ParallelForceLaw::state() const {
  py::dict out;
  write_force_state(out);
  out["filter"] = Array(6, filter_.data());
  out["filter_acceleration"] = array3(filter_acceleration_);
  out["p_reference"] = array3(p_reference_);
  return out;
}

}  // namespace puma_native

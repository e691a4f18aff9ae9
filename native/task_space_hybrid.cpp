// HybridForceLaw (task_space_laws.hpp): HybridForceMotion.update of
// puma_control/controllers/hybrid_force.py, in its order: the integral (zero-order hold of the
// previous force error), the contact switch with hysteresis, then the motion and force loops.

#include <cmath>
#include <stdexcept>
#include <string>

#include "task_space_laws.hpp"

namespace puma_native {

HybridForceLaw::HybridForceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation,
                               const Array& frame_translation, double singular_threshold, double singular_damping,
                               const Array& p_d, const Array& v_d, const Array& a_d, const Array& f_d,
                               const Array& omega_p, const Array& omega_f, const Array& kp, const Array& kd,
                               const Array& kf, const Array& kdf, const Array& ki, bool integrating,
                               double engage_force, double release_force)
    : TaskSpaceLaw(plant, frame_joint, frame_rotation, frame_translation, singular_threshold, singular_damping, p_d,
                   v_d, a_d),
      f_d_(row_table(f_d, "f_d")),
      omega_p_(matrix3(omega_p, "omega_p")),
      omega_f_(matrix3(omega_f, "omega_f")),
      kp_(matrix3(kp, "kp")),
      kd_(matrix3(kd, "kd")),
      kf_(matrix3(kf, "kf")),
      kdf_(matrix3(kdf, "kdf")),
      ki_(matrix3(ki, "ki")),
      integrating_(integrating),
      engage_force_(engage_force),
      release_force_(release_force) {
  if (f_d_.rows() != p_d_.rows()) throw std::invalid_argument("f_d must have one row per control instant");
  if (!(release_force < engage_force)) throw std::invalid_argument("release_force must be below engage_force");
  reset(0.0, Vector::Zero(nv()), Vector::Zero(nv()), Eigen::Vector3d::Zero());
}

void HybridForceLaw::reset(double t0, const ConstRef&, const ConstRef&, const Eigen::Vector3d& force) {
  finite_force(force);
    t_last_ = t0;
  engaged_ = false;
  engagements_ = 0;
  integral_.setZero();
  held_error_.setZero();
  command_.setZero();
  for (Eigen::Vector3d* telemetry : {&p_desired_, &p_error_, &f_desired_, &f_measured_, &f_error_}) {
    telemetry->setConstant(not_a_number);
  }
}

void HybridForceLaw::update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v,
                            const Eigen::Vector3d& measured, Eigen::Ref<Vector> tau, double* telemetry) {
  check_instant(m);
  const Eigen::Vector3d& force = finite_force(measured);
  const double dt = t - t_last_;
  if (dt < 0.0) throw std::invalid_argument("update at t = " + std::to_string(t) + " s is before the previous one");
  if (engaged_ && integrating_ && dt > 0.0) {
    const Eigen::Vector3d increment = dt * held_error_;
    integral_ = integral_ + increment;
  }
  t_last_ = t;

  const Eigen::Vector3d normal_force = omega_f_ * force;
  const double normal = std::sqrt(normal_force.dot(normal_force));
  if (engaged_) {
    engaged_ = normal >= release_force_;
  } else if (normal >= engage_force_) {
    engaged_ = true;
    ++engagements_;
  }

  const Eigen::Vector3d p_d = p_d_.row(m).transpose(), v_d = v_d_.row(m).transpose(), a_d = a_d_.row(m).transpose();
  const TaskSpaceState& ts = task_state(q, v);
  const Eigen::Vector3d p_error = ts.position - p_d;
  const Eigen::Vector3d damper = kd_ * (v_d - ts.velocity), spring = kp_ * p_error;
  const Eigen::Vector3d u_p = (a_d + damper) - spring;
  const Eigen::Vector3d f_desired = f_d_.row(m).transpose();
  const Eigen::Vector3d f_error = f_desired - force;
  Eigen::Vector3d task_force;
  if (engaged_) {
    const Eigen::Vector3d feedback = kf_ * f_error, force_damper = kdf_ * ts.velocity;
    Eigen::Vector3d u_f = (f_desired + feedback) - force_damper;
    if (integrating_) {
      const Eigen::Vector3d integral_term = ki_ * integral_;
      u_f = u_f + integral_term;
    }
    command_ = omega_f_ * u_f;
    const Eigen::Vector3d motion = omega_p_ * u_p;
    const Eigen::Vector3d inertial = ts.inertia * motion;
    task_force = ((inertial + ts.coriolis_force) + ts.gravity_force) + command_;
    held_error_ = omega_f_ * f_error;
  } else {
    command_.setZero();
    const Eigen::Vector3d inertial = ts.inertia * u_p;
    task_force = (inertial + ts.coriolis_force) + ts.gravity_force;
    held_error_.setZero();
  }
  joint_torque(task_force, tau);

  p_desired_ = p_d, p_error_ = p_error;
  f_desired_ = f_desired, f_measured_ = force, f_error_ = f_error;
  double* out = put3(put3(put3(telemetry, p_desired_), p_error_), f_desired_);
  out = put3(put3(put3(put3(out, f_measured_), f_error_), command_), integral_);
  out[0] = engaged_ ? 1.0 : 0.0;
  out[1] = static_cast<double>(engagements_);
  out[2] = singular_;
  out[3] = sigma_min_;
}

py::dict HybridForceLaw::state() const {
  py::dict out;
  out["t_last"] = t_last_;
  out["engaged"] = engaged_;
  out["engagements"] = engagements_;
  out["integral"] = array3(integral_);
  out["held_error"] = array3(held_error_);
  out["command"] = array3(command_);
  out["p_desired"] = array3(p_desired_);
  out["p_error"] = array3(p_error_);
  out["force_desired"] = array3(f_desired_);
  out["force_measured"] = array3(f_measured_);
  out["force_error"] = array3(f_error_);
  out["singular"] = singular_;
  out["min_singular_value"] = sigma_min_;
  return out;
}

}  // namespace puma_native

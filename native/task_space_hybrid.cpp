// HybridForceLaw (task_space_laws.hpp): HybridForceMotion.update of
// puma_control/controllers/hybrid_force.py, in its order: the integral (zero-order hold of the
// previous force error), the contact switch with hysteresis, then the motion and force loops.

#include <cmath>
#include <stdexcept>

#include "task_space_laws.hpp"

namespace puma_native {

HybridForceLaw::HybridForceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation,
                               const Array& frame_translation, double singular_threshold, double singular_damping,
                               const Array& p_d, const Array& v_d, const Array& a_d, const Array& f_d,
                               const Array& omega_p, const Array& omega_f, const Array& kp, const Array& kd,
                               const Array& kf, const Array& kdf, const Array& ki, bool integrating,
                               double engage_force, double release_force)
    : ForceLaw(plant, frame_joint, frame_rotation, frame_translation, singular_threshold, singular_damping, p_d, v_d,
               a_d, f_d),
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
  if (!(release_force < engage_force)) throw std::invalid_argument("release_force must be below engage_force");
  reset(0.0, Vector::Zero(nv()), Vector::Zero(nv()), Eigen::Vector3d::Zero());
}

void HybridForceLaw::reset(double t0, const ConstRef&, const ConstRef&, const Eigen::Vector3d& force) {
  reset_force_law(t0, force);
  engaged_ = false;
  engagements_ = 0;
  integral_.setZero();
  command_.setZero();
}

void HybridForceLaw::update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v,
                            const Eigen::Vector3d& force, Eigen::Ref<Vector> tau, double* telemetry) {
  const double dt = begin_update(m, t, force);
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

  log_force_law(p_d, p_error, f_desired, force, f_error);
  double* out = put3(put3(put3(telemetry, p_desired_), p_error_), f_desired_);
  out = put3(put3(put3(put3(out, f_measured_), f_error_), command_), integral_);
  out[0] = engaged_ ? 1.0 : 0.0;
  out[1] = static_cast<double>(engagements_);
  out[2] = singular_;
  out[3] = sigma_min_;
}

py::dict HybridForceLaw::state() const {
  py::dict out;
  write_force_state(out);
  out["engaged"] = engaged_;
  out["engagements"] = engagements_;
  out["integral"] = array3(integral_);
  out["command"] = array3(command_);
  return out;
}

}  // namespace puma_native

// ImpedanceLaw (task_space_laws.hpp): TaskSpaceImpedance.update of
// puma_control/controllers/impedance.py, in its order.

#include <stdexcept>

#include "task_space_laws.hpp"

namespace puma_native {

double* put3(double* telemetry, const Eigen::Vector3d& values) {
  Eigen::Map<Eigen::Vector3d> target(telemetry);
  target = values;
  return telemetry + 3;
}

Array array3(const Eigen::Vector3d& values) { return Array(3, values.data()); }

ImpedanceLaw::ImpedanceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation,
                           const Array& frame_translation, double singular_threshold, double singular_damping,
                           const Array& p_d, const Array& v_d, const Array& a_d, const Array& stiffness,
                           const Array& damping)
    : TaskSpaceLaw(plant, frame_joint, frame_rotation, frame_translation, singular_threshold, singular_damping, p_d,
                   v_d, a_d),
      stiffness_(matrix3(stiffness, "stiffness")),
      damping_(matrix3(damping, "damping")) {
  for (Eigen::Vector3d* telemetry : {&p_desired_, &p_error_, &task_force_}) telemetry->setConstant(not_a_number);
  task_inertia_.setConstant(not_a_number);
}

void ImpedanceLaw::reset(double, const ConstRef&, const ConstRef&, const Eigen::Vector3d&) {
  // The law has no state: the Python reset only computes a first output.
}

void ImpedanceLaw::update(py::ssize_t m, double, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d&,
                          Eigen::Ref<Vector> tau, double* telemetry) {
  check_instant(m);
  const TaskSpaceState& ts = task_state(q, v);
  const Eigen::Vector3d p_d = p_d_.row(m).transpose(), v_d = v_d_.row(m).transpose(), a_d = a_d_.row(m).transpose();
  const Eigen::Vector3d error = ts.position - p_d;
  const Eigen::Vector3d inertial = ts.inertia * a_d, damper = damping_ * (v_d - ts.velocity);
  const Eigen::Vector3d spring = stiffness_ * error;
  const Eigen::Vector3d force = (((inertial + damper) - spring) + ts.coriolis_force) + ts.gravity_force;
  joint_torque(force, tau);
  p_desired_ = p_d, p_error_ = error, task_force_ = force, task_inertia_ = ts.inertia;
  double* out = put3(put3(put3(telemetry, p_d), error), force);
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> inertia(out);
  inertia = ts.inertia;
  out[9] = singular_;
  out[10] = sigma_min_;
}

py::dict ImpedanceLaw::state() const {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> inertia = task_inertia_;
  py::dict out;
  out["p_desired"] = array3(p_desired_);
  out["p_error"] = array3(p_error_);
  out["task_force"] = array3(task_force_);
  out["task_inertia"] = Array({3, 3}, inertia.data());
  out["singular"] = singular_;
  out["min_singular_value"] = sigma_min_;
  return out;
}

}  // namespace puma_native

// The task-space dynamics and the task-space law base of task_space.hpp, in the order of
// puma_control/model/task_space.py (task_space_dynamics) and controllers/task_space_base.py.

#include "task_space.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <string>

namespace puma_native {

TaskSpaceDynamics::TaskSpaceDynamics(Plant& plant, const FrameOnJoint& frame, double singular_threshold,
                                     double damping)
    : plant_(plant), frame_(frame), threshold_(singular_threshold), damping_(damping), mass_lu_(plant.nv()) {
  if (!(singular_threshold > 0.0) || !(damping > 0.0)) {
    throw std::invalid_argument("singular_threshold and singular_damping must be positive");
  }
  if (plant.nv() < 3) throw std::invalid_argument("a position task needs at least 3 joints");
  const int n = plant.nv();
  state_.jacobian.resize(3, n);
  h_inv_jt_.resize(n, 3);
  jbar_t_.resize(3, n);
  coriolis_.resize(n);
}

const TaskSpaceState& TaskSpaceDynamics::compute(const ConstRef& q, const ConstRef& v) {
  plant_.frame_terms(q, v, frame_, terms_);
  TaskSpaceState& out = state_;
  out.jacobian = terms_.jacobian.topRows<3>();
  const Eigen::Vector3d jacobian_dot_v = terms_.jacobian_dot_v.head<3>();
  coriolis_ = terms_.nonlinear_effects - terms_.gravity;  // C v

  // sigma_min: the smallest singular value of J (numpy: LAPACK dgesdd; here one-sided Jacobi).
  const Eigen::JacobiSVD<Matrix3X> svd(out.jacobian);
  out.min_singular_value = svd.singularValues()(2);
  mass_lu_.compute(terms_.mass_matrix);
  h_inv_jt_ = mass_lu_.solve(out.jacobian.transpose());  // H^-1 J^T
  Eigen::Matrix3d mobility = out.jacobian * h_inv_jt_;    // J H^-1 J^T
  out.damped = out.min_singular_value < threshold_;
  if (out.damped) {
    const double ratio = out.min_singular_value / threshold_;
    const double trace = (mobility(0, 0) + mobility(1, 1)) + mobility(2, 2);
    const double rho = damping_ * damping_ * (1.0 - ratio * ratio) * trace / 3.0;
    mobility.diagonal().array() += rho;
  }
  mobility_lu_.compute(mobility);
  const Eigen::Matrix3d inverse = mobility_lu_.solve(Eigen::Matrix3d::Identity());
  out.inertia = 0.5 * (inverse + inverse.transpose());
  jbar_t_ = out.inertia * h_inv_jt_.transpose();  // Jbar^T = Hp J H^-1
  out.position = terms_.position;
  out.velocity = out.jacobian * v;
  out.coriolis_force = jbar_t_ * coriolis_ - out.inertia * jacobian_dot_v;
  out.gravity_force = jbar_t_ * terms_.gravity;
  return out;
}

RowTable row_table(const Array& table, const char* name) {
  if (table.ndim() != 2 || table.shape(1) != 3) {
    throw std::invalid_argument(std::string(name) + " must be a (instants, 3) table");
  }
  return Eigen::Map<const RowTable>(table.data(), table.shape(0), 3);
}

Eigen::Matrix3d matrix3(const Array& matrix, const char* name) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(checked(matrix, 9, name));
}

TaskSpaceLaw::TaskSpaceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation,
                           const Array& frame_translation, double singular_threshold, double singular_damping,
                           const Array& p_d, const Array& v_d, const Array& a_d)
    : dynamics_(plant, plant.frame_on_joint(frame_joint, frame_rotation, frame_translation), singular_threshold,
                singular_damping),
      p_d_(row_table(p_d, "p_d")),
      v_d_(row_table(v_d, "v_d")),
      a_d_(row_table(a_d, "a_d")) {
  if (v_d_.rows() != p_d_.rows() || a_d_.rows() != p_d_.rows()) {
    throw std::invalid_argument("p_d, v_d and a_d must have one row per control instant each");
  }
}

void TaskSpaceLaw::check_instant(py::ssize_t m) const {
  if (m < 0 || m >= p_d_.rows()) {
    throw std::out_of_range("control instant " + std::to_string(m) + " is not one of the " +
                            std::to_string(p_d_.rows()) + " prepared instants");
  }
}

const TaskSpaceState& TaskSpaceLaw::task_state(const ConstRef& q, const ConstRef& v) {
  state_ = &dynamics_.compute(q, v);
  singular_ = state_->damped ? 1.0 : 0.0;
  sigma_min_ = state_->min_singular_value;
  return *state_;
}

void TaskSpaceLaw::joint_torque(const Eigen::Vector3d& task_force, Eigen::Ref<Vector> tau) const {
  tau.noalias() = state_->jacobian.transpose() * task_force;
}

const Eigen::Vector3d& TaskSpaceLaw::finite_force(const Eigen::Vector3d& force) {
  if (!force.allFinite()) throw std::invalid_argument("the measured contact force contains NaN or inf");
  return force;
}

}  // namespace puma_native

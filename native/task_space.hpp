// What the compiled task-space laws share (the twins of puma_control/controllers/
// task_space_base.py and its subclasses): the task-space dynamics of a frame's position at one
// state (model/task_space.py, task_space_dynamics with task="position"), the reference tables
// that the controller's prepare(times) sampled in Python, and a Law base that holds both.
//
// Task: the position p of a frame's origin, world axes [m]. With H, C v + g, g, J (3 rows,
// LOCAL_WORLD_ALIGNED) and J' v from one Plant::frame_terms pass:
//
//   Hp = (J H^-1 J^T + rho I)^-1 (rho = 0 away from singularities), symmetrised,
//   Jbar^T = Hp J H^-1,  Cp p' = Jbar^T C v - Hp J' v,  Gp = Jbar^T g.
//
// The formulas and their order are the Python ones: H^-1 J^T by LU with partial pivoting (as
// LAPACK dgesv), Hp as the LU inverse (dgesv against I), sigma_min from an SVD. The
// factorisations are Eigen's, not LAPACK's, so the numbers agree to round-off, not bit for bit
// (tests/test_native_task_space*.py state the tolerance).

#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <limits>

#include "law.hpp"
#include "plant.hpp"

namespace puma_native {

using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using RowTable = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// The task-space quantities of one state (TaskSpaceDynamics of model/task_space.py), world axes.
struct TaskSpaceState {
  Eigen::Vector3d position;        // frame origin p [m]
  Eigen::Vector3d velocity;        // p' = J v [m/s]
  Matrix3X jacobian;               // J, position rows (3, nv) [m/rad]
  Eigen::Matrix3d inertia;         // Hp [kg]
  Eigen::Vector3d coriolis_force;  // Cp p' [N]
  Eigen::Vector3d gravity_force;   // Gp [N]
  double min_singular_value = 0;   // sigma_min of J [m/rad]
  bool damped = false;             // the damped inverse was used
};

// task_space_dynamics(model, q, v, frame, singular_threshold=..., damping=...) on a Plant.
class TaskSpaceDynamics {
 public:
  // `plant` is the controller's model (kept alive by the Python binding), `frame` the task
  // frame, `singular_threshold` [m/rad] and the dimensionless `damping` those of the Python
  // controller.
  TaskSpaceDynamics(Plant& plant, const FrameOnJoint& frame, double singular_threshold, double damping);
  // The dynamics at (q [rad], v [rad/s]); valid until the next call.
  const TaskSpaceState& compute(const ConstRef& q, const ConstRef& v);
  int nv() const { return plant_.nv(); }

 private:
  Plant& plant_;
  FrameOnJoint frame_;
  double threshold_, damping_;
  FrameTerms terms_;
  TaskSpaceState state_;
  Eigen::PartialPivLU<Matrix> mass_lu_;
  Eigen::PartialPivLU<Eigen::Matrix3d> mobility_lu_;
  Matrix h_inv_jt_;   // H^-1 J^T (nv, 3)
  Matrix3X jbar_t_;   // Jbar^T (3, nv)
  Vector coriolis_;   // C v (nv)
};

// A (rows, 3) table of one quantity at the control instants (C order), copied from NumPy.
RowTable row_table(const Array& table, const char* name);
// A 3x3 matrix from a C-order NumPy array of 9 numbers.
Eigen::Matrix3d matrix3(const Array& matrix, const char* name);

// The base of the three task-space laws: the dynamics, the prepared position reference
// (p_d [m], p_d' [m/s], p_d'' [m/s^2] at each control instant) and the torque J^T F.
class TaskSpaceLaw : public Law {
 public:
  TaskSpaceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation, const Array& frame_translation,
               double singular_threshold, double singular_damping, const Array& p_d, const Array& v_d,
               const Array& a_d);
  int nv() const override { return dynamics_.nv(); }
  // Instants the reference tables hold.
  py::ssize_t instants() const { return p_d_.rows(); }

 protected:
  // Throws std::out_of_range (a Python IndexError) for an instant the tables do not hold.
  void check_instant(py::ssize_t m) const;
  // The task-space dynamics at (q, v), kept for joint_torque and the singularity telemetry.
  const TaskSpaceState& task_state(const ConstRef& q, const ConstRef& v);
  // tau = J^T F [N m] of the state last computed.
  void joint_torque(const Eigen::Vector3d& task_force, Eigen::Ref<Vector> tau) const;
  // The sensed force, checked finite (std::invalid_argument otherwise), as the Python
  // measured_contact_force.
  static const Eigen::Vector3d& finite_force(const Eigen::Vector3d& force);

  TaskSpaceDynamics dynamics_;
  RowTable p_d_, v_d_, a_d_;
  double singular_ = 0.0;  // telemetry of the last update: 1.0 if damped
  double sigma_min_ = std::numeric_limits<double>::quiet_NaN();
  const TaskSpaceState* state_ = nullptr;
};

}  // namespace puma_native

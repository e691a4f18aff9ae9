// The compiled twins of the three task-space controllers of puma_control/controllers/:
// TaskSpaceImpedance (impedance.py), ParallelForceMotion (parallel_force.py) and
// HybridForceMotion (hybrid_force.py). Each computes its controller's update in the same
// formulas and order, on the controller's model, from the reference and desired force that
// the controller's prepare(times) sampled at the run's control instants; its telemetry row is
// the Python telemetry() flattened in its key order (C order for matrices). Gains come as the
// Python controller holds them (3x3, world axes), including the matrices it derives once.

#pragma once

#include "task_space.hpp"

namespace puma_native {

// F = Hp a_d + D (v_d - p') - K (p - p_d) + Cp p' + Gp,  tau = J^T F.
// Telemetry (20): p_desired, p_error, task_force, task_inertia (3x3), singular, min_singular_value.
class ImpedanceLaw : public TaskSpaceLaw {
 public:
  // stiffness K [N/m] and damping D [N s/m], 3x3 each.
  ImpedanceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation, const Array& frame_translation,
               double singular_threshold, double singular_damping, const Array& p_d, const Array& v_d,
               const Array& a_d, const Array& stiffness, const Array& damping);
  int telemetry_width() const override { return 20; }
  void reset(double t0, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force) override;
  void update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force,
              Eigen::Ref<Vector> tau, double* telemetry) override;
  // The telemetry values of the last update, for the Python controller.
  py::dict state() const;

 private:
  Eigen::Matrix3d stiffness_, damping_;
  Eigen::Vector3d p_desired_, p_error_, task_force_;
  Eigen::Matrix3d task_inertia_;
};

// The base of the two force laws: the desired force at each control instant, the update clock,
// the force error held (zero-order hold) for the next update, and the telemetry both log.
class ForceLaw : public TaskSpaceLaw {
 protected:
  // f_d: the desired force at each control instant [N], one row per row of p_d.
  ForceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation, const Array& frame_translation,
           double singular_threshold, double singular_damping, const Array& p_d, const Array& v_d,
           const Array& a_d, const Array& f_d);
  // The clock at t0, no force error held and the logged values "not computed yet" (NaN).
  void reset_force_law(double t0, const Eigen::Vector3d& force);
  // The checked instant and sensed force of an update at t [s]; returns the time since the
  // previous update [s], refused (std::invalid_argument) when negative. The clock is not moved.
  double begin_update(py::ssize_t m, double t, const Eigen::Vector3d& measured) const;
  // Keeps the values of this update for state().
  void log_force_law(const Eigen::Vector3d& p_desired, const Eigen::Vector3d& p_error,
                     const Eigen::Vector3d& f_desired, const Eigen::Vector3d& f_measured,
                     const Eigen::Vector3d& f_error);
  // Writes t_last, held_error, the logged values and the singularity telemetry into `out`.
  void write_force_state(py::dict& out) const;

  RowTable f_d_;
  double t_last_ = 0.0;
  Eigen::Vector3d held_error_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_desired_, p_error_, f_desired_, f_measured_, f_error_;
};

// Force filter K_A p_f'' + K_V p_f' = f_d - f advanced by its exact zero-order-hold step
// (phi, gamma of the control period, computed in Python), p_r = p_d + p_f,
// u0 = p_r'' + Hm^-1 D (p_r' - p') - Hm^-1 K (p - p_r),  tau = J^T (Hp u0 + Cp p' + Gp + f).
// Telemetry (29): p_desired, p_reference, p_error, force_desired, force_measured,
// force_error, filter_position, filter_velocity, filter_acceleration, singular,
// min_singular_value.
class ParallelForceLaw : public ForceLaw {
 public:
  // f_d: the desired force at each instant [N]; hm_inv_d [1/s], hm_inv_k [1/s^2], ka_inv
  // [m/(N s^2)], ka_inv_kv [1/s] (3x3 each); phi (6x6) and gamma (6x3) of the step
  // discrete_dt [s]; the filter state [p_f; p_f'] and the held force error to start from.
  ParallelForceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation,
                   const Array& frame_translation, double singular_threshold, double singular_damping,
                   const Array& p_d, const Array& v_d, const Array& a_d, const Array& f_d, const Array& hm_inv_d,
                   const Array& hm_inv_k, const Array& ka_inv, const Array& ka_inv_kv, const Array& phi,
                   const Array& gamma, double discrete_dt);
  int telemetry_width() const override { return 29; }
  void reset(double t0, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force) override;
  void update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force,
              Eigen::Ref<Vector> tau, double* telemetry) override;
  // The internal state for the Python controller: t_last, filter (6), filter_acceleration,
  // held_error, and the telemetry values of the last update.
  py::dict state() const;

 private:
  Eigen::Matrix3d hm_inv_d_, hm_inv_k_, ka_inv_, ka_inv_kv_;
  Eigen::Matrix<double, 6, 6> phi_;
  Eigen::Matrix<double, 6, 3> gamma_;
  double discrete_dt_;
  Vector6 filter_ = Vector6::Zero();
  Eigen::Vector3d filter_acceleration_, p_reference_;
};

// u_p = p_r'' + K_d (p_r' - p') - K_p (p - p_r),  u_f = f_d + K_f (f_d - f) - K_df p' (+ K_i int),
// tau = J^T (Hp Omega_p u_p + Cp p' + Gp + Omega_f u_f) engaged, J^T (Hp u_p + Cp p' + Gp) not;
// engages at |Omega_f f| >= engage_force, releases below release_force.
// Telemetry (25): p_desired, p_error, force_desired, force_measured, force_error,
// force_command, force_integral, engaged, engagements, singular, min_singular_value.
class HybridForceLaw : public ForceLaw {
 public:
  // f_d: the desired force at each instant [N]; projectors Omega_p, Omega_f; gains kp
  // [1/s^2], kd [1/s], kf [-], kdf [N s/m], ki [1/s] (3x3 each); integrating: K_i != 0;
  // engage_force and release_force [N].
  HybridForceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation, const Array& frame_translation,
                 double singular_threshold, double singular_damping, const Array& p_d, const Array& v_d,
                 const Array& a_d, const Array& f_d, const Array& omega_p, const Array& omega_f, const Array& kp,
                 const Array& kd, const Array& kf, const Array& kdf, const Array& ki, bool integrating,
                 double engage_force, double release_force);
  int telemetry_width() const override { return 25; }
  void reset(double t0, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force) override;
  void update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force,
              Eigen::Ref<Vector> tau, double* telemetry) override;
  // The internal state for the Python controller: t_last, engaged, engagements, integral,
  // held_error, command, and the telemetry values of the last update.
  py::dict state() const;

 private:
  Eigen::Matrix3d omega_p_, omega_f_, kp_, kd_, kf_, kdf_, ki_;
  bool integrating_;
  double engage_force_, release_force_;
  bool engaged_ = false;
  long engagements_ = 0;
  Eigen::Vector3d integral_, command_;
};

// Writes `values` to telemetry[0..2] and returns telemetry + 3.
double* put3(double* telemetry, const Eigen::Vector3d& values);
// A new NumPy array holding a copy of `values`.
Array array3(const Eigen::Vector3d& values);
// The telemetry's "not computed yet", as the Python controllers' NaN.
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// The three laws' classes in the module (task_space_laws.cpp).
void bind_task_space_laws(py::module_& module);

}  // namespace puma_native

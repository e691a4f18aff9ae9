// The environment compiled: the elements of puma_control/environment/ that push on the
// end-effector (the fixed penalty wall, the two wall bodies, the applied wrench), their force
// profiles of time (puma_control/trajectories/profiles.py), and the simulator's integration
// step of y = [q, v, environment state] with the wrench entering as tau + J^T f_ext.
//
// Conventions are the Python package's: f_ext = [force; torque] is the wrench the environment
// applies to the end-effector at its frame's origin, world axes; the force sensor reads the
// negated sum of the contact elements' forces. Each element's arithmetic follows its Python
// class in order (compiled without fused multiply-add), and the Python classes stay the
// reference: tests/test_native_environment*.py hold the two equal.

#pragma once

#include <memory>
#include <vector>

#include "plant.hpp"

namespace puma_native {

// A force profile of time: Constant, Ramp or Steps (Step is one-jump Steps), with `dim`
// numbers per value (1 for a scalar profile).
class Profile {
 public:
  static Profile constant(const Array& value);
  // The ramp's rate is (end - start) / (t_end - t_start) as the Python class computed it.
  static Profile ramp(double t_start, double t_end, const Array& start, const Array& end, const Array& rate);
  // levels: (len(times) + 1, dim), the value before times[0] first; times strictly increasing.
  static Profile steps(const Array& times, const Array& levels);
  int dim() const { return dim_; }
  // The value at t [s], written to out (dim numbers).
  void value(double t, double* out) const;
  Array value_py(double t) const;

 private:
  enum class Kind { kConstant, kRamp, kSteps };
  Kind kind_ = Kind::kConstant;
  int dim_ = 1;
  double t_start_ = 0.0, t_end_ = 0.0;
  Vector start_, end_, rate_;
  std::vector<double> times_;
  std::vector<Vector> levels_;
};

// The end-effector frame's state, world axes: origin [m], its velocity [m/s], rotation frame ->
// world, angular velocity [rad/s].
struct EndEffector {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
};

// One element (environment.cpp has the walls and the wrench).
class Element {
 public:
  explicit Element(bool contact) : contact_(contact) {}
  virtual ~Element() = default;
  bool contact() const { return contact_; }
  virtual int state_size() const = 0;
  virtual int log_width() const = 0;
  // f_ext of this element (6) and the rate of its state (state_size() numbers).
  virtual void evaluate(double t, const EndEffector& ee, const double* state, Vector6& wrench, double* rate) const = 0;
  // Its logged signals, in the order of the Python element's log() (log_width() numbers).
  virtual void log(double t, const EndEffector& ee, const double* state, double* out) const = 0;

 private:
  bool contact_;
};

class Environment {
 public:
  // A wall: kind "fixed" (PenaltyWall, no state), "prescribed" (PrescribedForceWall, pushed by
  // `force` [N]) or "spring" (SpringWall), state [s, s_dot] for the bodies; normal (3) unit,
  // toward the robot; height = point . normal [m]; stiffness [N/m], damping [N s/m], mass [kg],
  // ground stiffness [N/m] and damping [N s/m] of the bodies.
  void add_wall(const std::string& kind, const Array& normal, double height, double stiffness, double damping,
                double mass, double ground_stiffness, double ground_damping, const Profile* force);
  // An applied wrench: `profile` of 3 (a force [N]) or 6 numbers (a wrench [N; N m]), in world
  // axes or in the end-effector's (ee_axes); `contact`: whether the force sensor sees it.
  void add_wrench(const Profile& profile, bool ee_axes, bool contact);
  int state_size() const { return state_size_; }
  int log_width() const { return log_width_; }
  // The total wrench, the contact elements' part of it (6 each, world axes) and the stacked
  // state rates (state_size()).
  void evaluate(double t, const EndEffector& ee, const double* state, Vector6& total, Vector6& contact,
                double* rate) const;
  // Every element's log, stacked (log_width()).
  void log(double t, const EndEffector& ee, const double* state, double* out) const;

  // Python checks: (total, contact, rate) and the log at an end-effector state.
  py::tuple evaluate_py(double t, const Array& position, const Array& velocity, const Array& rotation,
                        const Array& angular_velocity, const Array& state) const;
  Array log_py(double t, const Array& position, const Array& velocity, const Array& rotation,
               const Array& angular_velocity, const Array& state) const;

 private:
  void add(std::unique_ptr<Element> element);
  std::vector<std::unique_ptr<Element>> elements_;
  std::vector<int> state_offsets_, log_offsets_;
  int state_size_ = 0, log_width_ = 0;
};

// The simulator's step with an environment (Simulator._derivative in
// puma_control/simulation/simulator.py with rk4_step or semi_implicit_euler_step of
// integrators.py): the plant's joint torque held, the environment's wrench at the plant's
// end-effector frame at every stage, the first stage reusing the interaction observed at the
// step's start.
class EnvironmentStep {
 public:
  EnvironmentStep(Plant& plant, const Environment& environment, const FrameOnJoint& frame);
  // The interaction at (t, q, v, state): the end-effector, the wrenches and the state rate,
  // kept for the first stage of the step that starts there.
  void observe(double t, const ConstRef& q, const ConstRef& v, const double* state);
  const Environment& environment() const { return environment_; }
  const EndEffector& ee() const { return ee_; }
  const Vector6& wrench() const { return wrench_; }
  const Vector6& contact() const { return contact_; }
  // One step of the plant's integrator (Plant::configure) from the observed state under tau
  // [N m] to (q_next, v_next, state_next).
  void integrate(double t, const ConstRef& q, const ConstRef& v, const double* state, const ConstRef& tau,
                 Eigen::Ref<Vector> q_next, Eigen::Ref<Vector> v_next, double* state_next);

 private:
  // The joint accelerations at a stage (and the state rate, into rate), the interaction
  // evaluated there.
  void stage(double t, const ConstRef& q, const ConstRef& v, const Vector& state, const ConstRef& tau, Vector& a,
             Vector& rate);
  void accelerations(const ConstRef& q, const ConstRef& v, const ConstRef& tau, const Matrix6X& jacobian,
                     const Vector6& wrench, Vector& a);
  void interaction(double t, const ConstRef& q, const ConstRef& v, const double* state, EndEffector& ee,
                   Matrix6X& jacobian, Vector6& wrench, Vector6& contact, double* rate);

  Plant& plant_;
  const Environment& environment_;
  FrameOnJoint frame_;
  EndEffector ee_, stage_ee_;
  Matrix6X jacobian_, stage_jacobian_;
  Vector6 wrench_, contact_, stage_wrench_, stage_contact_;
  Vector rate_, r2_, r3_, r4_, s_stage_;
  Vector a1_, a2_, a3_, a4_, v2_, v3_, v4_, q_stage_, generalized_;
};

void bind_environment(py::module_& module);

}  // namespace puma_native

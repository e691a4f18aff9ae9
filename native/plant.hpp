// The compiled plant of puma_control._native: a fixed-base arm of revolute and prismatic joints
// (nq == nv) built from the Python model's arrays, its dynamics and frame kinematics on
// Pinocchio's algorithms, and the simulator's integration step.
//
// This header needs only Eigen and pybind11: Pinocchio stays inside plant.cpp (the class
// holds it behind a pointer), so the laws and environment elements of the other translation
// units compile in seconds. Every vector is in world axes; frame Jacobians and velocities are
// LOCAL_WORLD_ALIGNED (the frame's origin, world axes), linear rows first.

#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace puma_native {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style>;
using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using VectorMap = Eigen::Map<Vector>;
using ConstVectorMap = Eigen::Map<const Vector>;
using ConstRef = Eigen::Ref<const Vector>;

// The data of `array` after checking that it holds `size` numbers (std::invalid_argument,
// a Python ValueError, naming it otherwise).
const double* checked(const Array& array, py::ssize_t size, const char* name);

// A new NumPy array holding a copy of `vector`.
Array copy(const Vector& vector);

// A frame fixed to a joint: its placement (rotation, translation [m]) in the joint's frame.
struct FrameOnJoint {
  int joint = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// What puma_control.model.protocol.FrameDynamicsTerms holds, from one pass of
// computeAllTerms (kinematics at zero joint acceleration).
struct FrameTerms {
  Eigen::Matrix3d rotation;        // frame orientation, world axes
  Eigen::Vector3d position;        // frame origin [m]
  Matrix6X jacobian;               // [m/rad; 1] (6, nv)
  Vector6 jacobian_dot_v;          // classical acceleration of the frame at q'' = 0 [m/s^2; rad/s^2]
  Matrix mass_matrix;              // H, symmetric (nv, nv) [kg m^2]
  Vector nonlinear_effects;        // C v + g [N m]
  Vector gravity;                  // g [N m]
};

class Plant {
 public:
  // parents[i], kinds[i], axes (n, 3), rotations (n, 3, 3), translations (n, 3): joint i + 1
  // and its placement in its parent joint's frame; masses (n), levers (n, 3) [m] and
  // rotational inertias about the COM (n, 3, 3) [kg m^2] of the body on joint i + 1;
  // armature (n) [kg m^2]; gravity (3) [m/s^2].
  Plant(const std::vector<int>& parents, const std::vector<std::string>& kinds, const Array& axes,
        const Array& rotations, const Array& translations, const Array& masses, const Array& levers,
        const Array& inertias, const Array& armature, const Array& gravity);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  int nv() const;
  int njoints() const;  // joints, the universe (0) included

  // ---- dynamics and kinematics (results live in the plant until its next call) ----
  const Vector& aba(const ConstRef& q, const ConstRef& v, const ConstRef& tau);  // q'' [rad/s^2]
  const Vector& rnea(const ConstRef& q, const ConstRef& v, const ConstRef& a);   // tau [N m]
  const Matrix& mass_matrix(const ConstRef& q);                                 // H, symmetric
  // Pose and Jacobian of `frame` at q (one kinematics pass and the joint Jacobians).
  void frame_pose_and_jacobian(const ConstRef& q, const FrameOnJoint& frame, Eigen::Matrix3d& rotation,
                               Eigen::Vector3d& position, Matrix6X& jacobian);
  // Everything of FrameTerms at (q, v).
  void frame_terms(const ConstRef& q, const ConstRef& v, const FrameOnJoint& frame, FrameTerms& out);

  // ---- the simulator's step ----
  // "rk4" or "semi_implicit_euler", the step dt [s], the speed [rad/s] above which a state
  // counts as diverged, and the position limits (nv each; +-inf where a joint has none).
  void configure(const std::string& integrator, double dt, double max_speed, const Array& lower, const Array& upper);
  bool rk4() const { return rk4_; }
  double dt() const { return dt_; }
  // One step from (q, v) to (q_next, v_next) under the held tau, no environment.
  void integrate(const ConstRef& q, const ConstRef& v, const ConstRef& tau, Eigen::Ref<Vector> q_next,
                 Eigen::Ref<Vector> v_next);
  // 0, 1 if (q, v) is not finite or a joint is faster than max_speed, 2 if it is finite but a
  // joint is outside its limits.
  int status(const ConstRef& q, const ConstRef& v) const;

  // ---- Python entry points (see module.cpp) ----
  Array aba_py(const Array& q, const Array& v, const Array& tau);
  Array rnea_py(const Array& q, const Array& v, const Array& a);
  // Rows k -> k + 1 of qs and vs (shape (rows, nv)); returns status().
  int step(Array& qs, Array& vs, py::ssize_t k, const Array& tau);
  void frame_positions_and_velocities(const Array& qs, const Array& vs, py::ssize_t rows, py::ssize_t joint,
                                      const Array& rotation, const Array& translation, Array& positions,
                                      Array& velocities);
  // Python check of frame_terms: (rotation, position, jacobian, jacobian_dot_v, H, C v + g, g).
  py::tuple frame_terms_py(const Array& q, const Array& v, py::ssize_t joint, const Array& rotation,
                           const Array& translation);

  ConstVectorMap map(const Array& array, const char* name) const;
  // The plant's pinocchio::Model and Data (arm_model.hpp), for a unit that calls an
  // algorithm this class does not wrap.
  struct Pinocchio;
  Pinocchio& pinocchio() { return *pin_; }
  FrameOnJoint frame_on_joint(py::ssize_t joint, const Array& rotation, const Array& translation) const;

 private:
  std::unique_ptr<Pinocchio> pin_;
  Vector a1_, a2_, a3_, a4_, v2_, v3_, v4_, stage_;
  bool rk4_ = true;
  double dt_ = 1e-3, max_speed_ = 1e3;
  Vector lower_, upper_;
};

// Registration of each translation unit's classes and functions in the module (module.cpp).
void bind_plant(py::module_& module);

}  // namespace puma_native

// The compiled twins of the sliding controllers (law.hpp): SlidingRobustLaw of
// puma_control/controllers/sliding_robust.py (constant or end-effector force bound F) and
// SlidingAdaptiveLaw of sliding_adaptive.py (all standard or the base parameters). Each keeps
// the Python update's arithmetic in its order; the Python classes stay the reference
// (tests/test_native_sliding*.py hold the two equal).
//
// Units: q [rad], v [rad/s], accelerations and F [rad/s^2], s and phi [rad/s], tau [N m].
// Matrices from Python are row-major (nv, nv) NumPy arrays; vectors are (nv,).

#pragma once

#include <Eigen/Core>
#include <vector>

#include "law.hpp"
#include "plant.hpp"

namespace puma_native {

// ---- Pinocchio algorithms the Plant does not wrap (sliding_laws_pinocchio.cpp) ----
// computeJointTorqueRegressor: Y with Y pi = H a + C(q, v) v + g, shape (nv, 10 nbodies).
void joint_torque_regressor(Plant& plant, const ConstRef& q, const ConstRef& v, const ConstRef& a, Matrix& out);
// nonLinearEffects: C(q, v) v + g [N m].
const Vector& nonlinear_effects(Plant& plant, const ConstRef& q, const ConstRef& v);

// A (rows, nv) row-major NumPy table, copied (the pre-sampled q_d, v_d, a_d of a run).
using Table = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
Table table_of(const Array& array, py::ssize_t columns, const char* name);
Matrix square_of(const Array& array, py::ssize_t size, const char* name);

// What the joint-space controllers share (controllers/joint_space_base.py): the reference
// table at the control instants, the tracking error and the time of the previous update.
class JointSpaceLaw : public Law {
 public:
  JointSpaceLaw(Plant& model, const Array& q_d, const Array& v_d, const Array& a_d);
  int nv() const override { return nv_; }
  double t_prev() const { return t_prev_; }
  bool was_reset() const { return reset_; }

 protected:
  // _advance: dt = t - t_prev [s] (std::invalid_argument if negative); resets first if never reset.
  double advance(double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force);
  // _track: sets desired_, error_ = q - q_d and error_rate_ = v - v_d at control instant m.
  void track(py::ssize_t m, const ConstRef& q, const ConstRef& v);
  void start(double t0) { t_prev_ = t0, reset_ = true; }

  Plant& model_;
  int nv_;
  Table q_d_, v_d_, a_d_;
  Vector desired_, error_, error_rate_;
  double t_prev_ = 0.0;
  bool reset_ = false;
};

// The end-effector force bound F(q) = |H(q)^-1 J(q)^T| d_max of model/disturbance_bound.py.
struct ForceBound {
  Plant* model = nullptr;  // the bound's model (the controller's, or another)
  FrameOnJoint frame;
  Vector d_max;            // (3,) [N] or (6,) [N; N m]
  bool world_axes = false;  // "world", else the frame's own axes ("ee")
  // F at q [rad/s^2] into out; mass: H(q) of the bound's model if already computed, or null.
  void evaluate(const ConstRef& q, const Matrix* mass, Vector& out);

 private:
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d position_;
  Matrix6X jacobian_;
  Matrix box_jacobian_, per_unit_;
};

class SlidingRobustLaw : public JointSpaceLaw {
 public:
  // lam, eta (nv); constant_bound (nv) used when bound is null; phi0 (nv) or empty (steady
  // width at reset); q_d_reset: the reference position at t0 (reference.evaluate(t0)).
  SlidingRobustLaw(Plant& model, const Array& q_d, const Array& v_d, const Array& a_d, const Array& lam,
                   const Array& eta, bool sign_switching, bool bound_at_desired, bool matrices,
                   const Array& constant_bound, const Array& phi0, const Array& q_d_reset);
  // The state-varying bound on `bound_model` (the controller's own model if share_mass).
  void set_force_bound(Plant& bound_model, py::ssize_t joint, const Array& rotation, const Array& translation,
                       const Array& d_max, bool world_axes, bool share_mass);
  int telemetry_width() const override { return 6 * nv_; }
  void reset(double t0, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force) override;
  void update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force,
              Eigen::Ref<Vector> tau, double* telemetry) override;
  // (phi, decay, decay_dt, t_prev): the boundary-layer state, for the Python controller.
  py::tuple state() const;

 private:
  void bound_at(const ConstRef& q, const Matrix* mass, Vector& out);

  Vector lam_, eta_, constant_, phi0_, q_d_reset_;
  bool sign_, desired_bound_, matrices_, varying_ = false, share_mass_ = false;
  ForceBound bound_;
  Vector phi_, decay_, s_, gain_, bound_now_, filter_input_, switch_, u_;
  double decay_dt_ = -1.0;
  Matrix mass_;
};

class SlidingAdaptiveLaw : public JointSpaceLaw {
 public:
  // k (nv, nv), lam (nv, nv), adaptation_gain (p, p) as matrices (their diagonals used where
  // they are diagonal, as the Python class does); columns: the base parameters' columns of
  // the standard regressor (empty: all); initial_estimate (p).
  SlidingAdaptiveLaw(Plant& model, const Array& q_d, const Array& v_d, const Array& a_d, const Array& k,
                     const Array& lam, const Array& adaptation_gain, const std::vector<int>& columns,
                     const Array& initial_estimate, bool two_call);
  int telemetry_width() const override { return 3 * nv_ + static_cast<int>(estimate_.size()); }
  void reset(double t0, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force) override;
  void update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force,
              Eigen::Ref<Vector> tau, double* telemetry) override;
  Array estimate() const { return copy(estimate_); }

 private:
  void sliding(py::ssize_t m, const ConstRef& q, const ConstRef& v);
  void regressor(const ConstRef& q, const ConstRef& v);

  Matrix k_, lam_, gain_;
  bool k_diagonal_, lam_diagonal_, gain_diagonal_, two_call_;
  Vector k_d_, lam_d_, gain_d_;
  std::vector<int> columns_;
  Vector initial_, estimate_, s_, v_r_, a_r_, gradient_, zeros_, w_, a_;
  Matrix call_, y_full_, y_;
};

void bind_sliding_laws(py::module_& module);

}  // namespace puma_native

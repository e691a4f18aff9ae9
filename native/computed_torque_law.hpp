// The compiled twin of puma_control.controllers.ComputedTorque with diagonal gains:
//
//     tau = RNEA(q, v, u) = H(q) u + C(q, v) v + g(q),   u = a_d - Kd (v - v_d) - Kp (q - q_d),
//
// on the controller's own model, its reference pre-sampled at the run's control instants.
// Telemetry row: q_desired (nv) [rad], then q_error = q - q_d (nv) [rad].

#pragma once

#include "law.hpp"

namespace puma_native {

class ComputedTorqueLaw : public Law {
 public:
  // model: the controller's model; q_d, v_d, a_d: (control instants, nv) reference
  // [rad, rad/s, rad/s^2]; kp [1/s^2], kd [1/s]: the diagonal gains (nv each).
  ComputedTorqueLaw(Plant& model, Array q_d, Array v_d, Array a_d, const Array& kp, const Array& kd);
  int nv() const override { return model_.nv(); }
  int telemetry_width() const override { return 2 * model_.nv(); }
  void reset(double, const ConstRef&, const ConstRef&, const Eigen::Vector3d&) override {}  // no state
  void update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force,
              Eigen::Ref<Vector> tau, double* telemetry) override;

 private:
  Plant& model_;
  Array q_d_, v_d_, a_d_;
  Vector kp_, kd_, error_, acceleration_;
};

void bind_computed_torque_law(py::module_& module);

}  // namespace puma_native

// The Pinocchio algorithms the sliding laws call that the Plant does not wrap (the joint-torque
// regressor, the nonlinear effects), and the laws' Python bindings. The only sliding unit that
// includes Pinocchio's algorithms (arm_model.hpp), so it is the only slow one to compile.

#include <pybind11/stl.h>

#include "arm_model.hpp"
#include "pinocchio/algorithm/regressor.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "sliding_laws.hpp"

namespace puma_native {

// flatten: inline the whole algorithm here (at -O2 the compiler keeps Eigen's small products on
// the regressor's 6 x 10 blocks as calls, about half the time); inlining does not change the
// arithmetic (no fused multiply-add, no reassociation), so the numbers stay Pinocchio's.
__attribute__((flatten)) void joint_torque_regressor(Plant& plant, const ConstRef& q, const ConstRef& v,
                                                     const ConstRef& a, Matrix& out) {
  Plant::Pinocchio& pin = plant.pinocchio();
  out = pinocchio::computeJointTorqueRegressor(pin.model, *pin.data, q, v, a);
}

const Vector& nonlinear_effects(Plant& plant, const ConstRef& q, const ConstRef& v) {
  Plant::Pinocchio& pin = plant.pinocchio();
  return pinocchio::nonLinearEffects(pin.model, *pin.data, q, v);
}

void bind_sliding_laws(py::module_& module) {
  // keep_alive<1, 2>: a law holds its model (and a bound its bound's model) by reference.
  py::class_<SlidingRobustLaw, Law>(module, "SlidingRobustLaw")
      .def(py::init<Plant&, const Array&, const Array&, const Array&, const Array&, const Array&, bool, bool, bool,
                    const Array&, const Array&, const Array&>(),
           py::arg("model"), py::arg("q_d"), py::arg("v_d"), py::arg("a_d"), py::arg("lam"), py::arg("eta"),
           py::arg("sign_switching"), py::arg("bound_at_desired"), py::arg("matrices"), py::arg("constant_bound"),
           py::arg("phi0"), py::arg("q_d_reset"), py::keep_alive<1, 2>())
      .def("set_force_bound", &SlidingRobustLaw::set_force_bound, py::arg("bound_model"), py::arg("joint"),
           py::arg("rotation"), py::arg("translation"), py::arg("d_max"), py::arg("world_axes"),
           py::arg("share_mass"), py::keep_alive<1, 2>())
      .def("state", &SlidingRobustLaw::state)
      .def_property_readonly("t_prev", &SlidingRobustLaw::t_prev)
      .def_property_readonly("was_reset", &SlidingRobustLaw::was_reset);
  py::class_<SlidingAdaptiveLaw, Law>(module, "SlidingAdaptiveLaw")
      .def(py::init<Plant&, const Array&, const Array&, const Array&, const Array&, const Array&, const Array&,
                    const std::vector<int>&, const Array&, bool>(),
           py::arg("model"), py::arg("q_d"), py::arg("v_d"), py::arg("a_d"), py::arg("k"), py::arg("lam"),
           py::arg("adaptation_gain"), py::arg("columns"), py::arg("initial_estimate"), py::arg("two_call"),
           py::keep_alive<1, 2>())
      .def_property_readonly("estimate", &SlidingAdaptiveLaw::estimate)
      .def_property_readonly("t_prev", &SlidingAdaptiveLaw::t_prev)
      .def_property_readonly("was_reset", &SlidingAdaptiveLaw::was_reset);
}

}  // namespace puma_native

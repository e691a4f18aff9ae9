// The Python bindings of the three compiled task-space laws (task_space_laws.hpp): built by
// the controllers' compiled_law() specs (puma_control/controllers/), checked against the
// Python updates by tests/test_native_task_space*.py.

#include "task_space_laws.hpp"

namespace puma_native {

void bind_task_space_laws(py::module_& module) {
  py::class_<TaskSpaceLaw, Law>(module, "TaskSpaceLaw")
      .def_property_readonly("instants", &TaskSpaceLaw::instants);
  // Every law keeps its plant (argument 2) alive while it lives.
  py::class_<ImpedanceLaw, TaskSpaceLaw>(module, "ImpedanceLaw")
      .def(py::init<Plant&, py::ssize_t, const Array&, const Array&, double, double, const Array&, const Array&,
                    const Array&, const Array&, const Array&>(),
           py::arg("plant"), py::arg("frame_joint"), py::arg("frame_rotation"), py::arg("frame_translation"),
           py::arg("singular_threshold"), py::arg("singular_damping"), py::arg("p_d"), py::arg("v_d"),
           py::arg("a_d"), py::arg("stiffness"), py::arg("damping"), py::keep_alive<1, 2>())
      .def("state", &ImpedanceLaw::state);
  py::class_<ParallelForceLaw, TaskSpaceLaw>(module, "ParallelForceLaw")
      .def(py::init<Plant&, py::ssize_t, const Array&, const Array&, double, double, const Array&, const Array&,
                    const Array&, const Array&, const Array&, const Array&, const Array&, const Array&,
                    const Array&, const Array&, double>(),
           py::arg("plant"), py::arg("frame_joint"), py::arg("frame_rotation"), py::arg("frame_translation"),
           py::arg("singular_threshold"), py::arg("singular_damping"), py::arg("p_d"), py::arg("v_d"),
           py::arg("a_d"), py::arg("f_d"), py::arg("hm_inv_d"), py::arg("hm_inv_k"), py::arg("ka_inv"),
           py::arg("ka_inv_kv"), py::arg("phi"), py::arg("gamma"), py::arg("discrete_dt"), py::keep_alive<1, 2>())
      .def("state", &ParallelForceLaw::state);
  py::class_<HybridForceLaw, TaskSpaceLaw>(module, "HybridForceLaw")
      .def(py::init<Plant&, py::ssize_t, const Array&, const Array&, double, double, const Array&, const Array&,
                    const Array&, const Array&, const Array&, const Array&, const Array&, const Array&,
                    const Array&, const Array&, const Array&, bool, double, double>(),
           py::arg("plant"), py::arg("frame_joint"), py::arg("frame_rotation"), py::arg("frame_translation"),
           py::arg("singular_threshold"), py::arg("singular_damping"), py::arg("p_d"), py::arg("v_d"),
           py::arg("a_d"), py::arg("f_d"), py::arg("omega_p"), py::arg("omega_f"), py::arg("kp"), py::arg("kd"),
           py::arg("kf"), py::arg("kdf"), py::arg("ki"), py::arg("integrating"), py::arg("engage_force"),
           py::arg("release_force"), py::keep_alive<1, 2>())
      .def("state", &HybridForceLaw::state);
}

}  // namespace puma_native

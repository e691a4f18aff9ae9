// The Law base class's Python entry points (law.hpp), for the laws' tests.

#include "law.hpp"

#include <stdexcept>

namespace puma_native {

namespace {

Eigen::Vector3d force_of(const Array& force) { return Eigen::Map<const Eigen::Vector3d>(checked(force, 3, "force")); }

}  // namespace

py::tuple Law::update_py(py::ssize_t m, double t, const Array& q, const Array& v, const Array& force) {
  const int n = nv();
  Vector tau(n), telemetry(telemetry_width());
  update(m, t, ConstVectorMap(checked(q, n, "q"), n), ConstVectorMap(checked(v, n, "v"), n), force_of(force), tau,
         telemetry.data());
  return py::make_tuple(copy(tau), copy(telemetry));
}

void Law::reset_py(double t0, const Array& q, const Array& v, const Array& force) {
  const int n = nv();
  reset(t0, ConstVectorMap(checked(q, n, "q"), n), ConstVectorMap(checked(v, n, "v"), n), force_of(force));
}

void bind_law(py::module_& module) {
  py::class_<Law>(module, "Law")
      .def_property_readonly("nv", &Law::nv)
      .def_property_readonly("telemetry_width", &Law::telemetry_width)
      .def("reset", &Law::reset_py, py::arg("t0"), py::arg("q"), py::arg("v"), py::arg("force"))
      .def("update", &Law::update_py, py::arg("m"), py::arg("t"), py::arg("q"), py::arg("v"), py::arg("force"));
}

}  // namespace puma_native

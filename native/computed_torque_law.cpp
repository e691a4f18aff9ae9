// The computed-torque law of computed_torque_law.hpp, in the Python update's order
// (puma_control/controllers/computed_torque.py).

#include "computed_torque_law.hpp"

#include <stdexcept>

namespace puma_native {

ComputedTorqueLaw::ComputedTorqueLaw(Plant& model, Array q_d, Array v_d, Array a_d, const Array& kp,
                                     const Array& kd)
    : model_(model), q_d_(std::move(q_d)), v_d_(std::move(v_d)), a_d_(std::move(a_d)) {
  const int n = model.nv();
  for (const Array* table : {&q_d_, &v_d_, &a_d_}) {
    if (table->ndim() != 2 || table->shape(1) != n || table->shape(0) != q_d_.shape(0)) {
      throw std::invalid_argument("q_d, v_d and a_d must be (control instants, nv) arrays of one shape");
    }
  }
  kp_ = model.map(kp, "kp");
  kd_ = model.map(kd, "kd");
  error_.resize(n);
  acceleration_.resize(n);
}

void ComputedTorqueLaw::update(py::ssize_t m, double, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d&,
                               Eigen::Ref<Vector> tau, double* telemetry) {
  const int n = model_.nv();
  if (m < 0 || m >= q_d_.shape(0)) throw std::out_of_range("the control instant is past the prepared reference");
  ConstVectorMap q_d(q_d_.data(m, 0), n), v_d(v_d_.data(m, 0), n), a_d(a_d_.data(m, 0), n);
  error_ = q - q_d;
  acceleration_ = (a_d - kd_.cwiseProduct(v - v_d)) - kp_.cwiseProduct(error_);
  tau = model_.rnea(q, v, acceleration_);
  VectorMap(telemetry, n) = q_d;
  VectorMap(telemetry + n, n) = error_;
}

void bind_computed_torque_law(py::module_& module) {
  py::class_<ComputedTorqueLaw, Law>(module, "ComputedTorqueLaw")
      .def(py::init<Plant&, Array, Array, Array, const Array&, const Array&>(), py::arg("model"), py::arg("q_d"),
           py::arg("v_d"), py::arg("a_d"), py::arg("kp"), py::arg("kd"), py::keep_alive<1, 2>());
}

}  // namespace puma_native

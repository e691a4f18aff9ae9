// The closed loop of closed_loop.hpp.

#include "closed_loop.hpp"

#include <stdexcept>
#include <string>

namespace puma_native {

namespace {

void check_rows(const Array& array, py::ssize_t rows, py::ssize_t width, const char* name) {
  if (array.ndim() != 2 || array.shape(0) != rows || array.shape(1) != width) {
    throw std::invalid_argument(std::string(name) + " must be a (" + std::to_string(rows) + ", " +
                                std::to_string(width) + ") array");
  }
}

}  // namespace

ClosedLoop::ClosedLoop(Plant& plant, py::ssize_t control_steps, double t0, Array q, Array v, Array tau,
                       Array tau_command)
    : plant_(plant),
      control_steps_(control_steps),
      rows_(q.ndim() == 2 ? q.shape(0) : 0),
      control_rows_(0),
      t0_(t0),
      q_(std::move(q)),
      v_(std::move(v)),
      tau_(std::move(tau)),
      tau_command_(std::move(tau_command)) {
  const int n = plant.nv();
  if (control_steps < 1 || rows_ < 1) throw std::invalid_argument("control_steps must be >= 1 and q hold a row");
  check_rows(q_, rows_, n, "q");
  check_rows(v_, rows_, n, "v");
  check_rows(tau_, rows_, n, "tau");
  check_rows(tau_command_, rows_, n, "tau_command");
  control_rows_ = (rows_ - 1) / control_steps + 1;
  held_ = Vector::Zero(n);
  command_ = Vector::Zero(n);
}

void ClosedLoop::set_law(Law& law, Array telemetry, const Array& torque_limit) {
  if (law.nv() != plant_.nv()) throw std::invalid_argument("the law's model and the plant have different nv");
  check_rows(telemetry, control_rows_, law.telemetry_width(), "telemetry");
  limited_ = torque_limit.size() != 0;
  if (limited_) limit_ = plant_.map(torque_limit, "torque_limit");
  law_ = &law;
  telemetry_ = std::move(telemetry);
}

void ClosedLoop::set_environment(const Environment& environment, py::ssize_t joint, const Array& rotation,
                                 const Array& translation, Array state, Array ee_position, Array ee_velocity,
                                 Array wrench, Array contact_force, Array log) {
  check_rows(state, rows_, environment.state_size(), "state");
  check_rows(ee_position, rows_, 3, "ee_position");
  check_rows(ee_velocity, rows_, 3, "ee_velocity");
  check_rows(wrench, rows_, 6, "wrench");
  check_rows(contact_force, rows_, 3, "contact_force");
  check_rows(log, rows_, environment.log_width(), "log");
  environment_ = std::make_unique<EnvironmentStep>(plant_, environment, plant_.frame_on_joint(joint, rotation, translation));
  state_ = std::move(state);
  ee_position_ = std::move(ee_position);
  ee_velocity_ = std::move(ee_velocity);
  wrench_ = std::move(wrench);
  contact_force_ = std::move(contact_force);
  log_ = std::move(log);
  observed_ = -1;
}

void ClosedLoop::record_outside(Array outside) {
  if (outside.ndim() != 1 || outside.shape(0) != rows_) throw std::invalid_argument("outside must have one number per row");
  outside_ = std::move(outside);
  record_outside_ = true;
}

void ClosedLoop::hold(const Array& tau) { held_ = plant_.map(tau, "tau"); }

double ClosedLoop::time(py::ssize_t k) const { return t0_ + static_cast<double>(k) * plant_.dt(); }

void ClosedLoop::observe(py::ssize_t k) {
  if (environment_ == nullptr) throw std::invalid_argument("observe: the loop has no environment");
  if (k < 0 || k >= rows_) throw std::invalid_argument("observe: row out of range");
  if (k == observed_) return;
  const int n = plant_.nv();
  const double t = time(k);
  const double* state = state_.data() + k * state_.shape(1);
  environment_->observe(t, ConstVectorMap(q_.data(k, 0), n), ConstVectorMap(v_.data(k, 0), n), state);
  const EndEffector& ee = environment_->ee();
  Eigen::Map<Eigen::Vector3d>(ee_position_.mutable_data(k, 0)) = ee.position;
  Eigen::Map<Eigen::Vector3d>(ee_velocity_.mutable_data(k, 0)) = ee.velocity;
  Eigen::Map<Vector6>(wrench_.mutable_data(k, 0)) = environment_->wrench();
  force_ = -environment_->contact().head<3>();  // the sensor reads the negated contact wrench
  Eigen::Map<Eigen::Vector3d>(contact_force_.mutable_data(k, 0)) = force_;
  if (log_.shape(1) != 0) {
    environment_->environment().log(t, ee, state, log_.mutable_data() + k * log_.shape(1));
  }
  observed_ = k;
}

bool ClosedLoop::control(py::ssize_t k) {
  const int n = plant_.nv();
  const py::ssize_t m = k / control_steps_;
  const double t = time(k);
  ConstVectorMap q(q_.data(k, 0), n), v(v_.data(k, 0), n);
  if (k == 0) law_->reset(t, q, v, force_);
  law_->update(m, t, q, v, force_, command_, telemetry_.mutable_data() + m * law_->telemetry_width());
  VectorMap(tau_command_.mutable_data(k, 0), n) = command_;
  if (!command_.allFinite()) return false;
  held_ = limited_ ? Vector(command_.cwiseMax(-limit_).cwiseMin(limit_)) : command_;  // numpy's clip
  VectorMap(tau_.mutable_data(k, 0), n) = held_;
  return true;
}

int ClosedLoop::step(py::ssize_t k) {
  const int n = plant_.nv();
  ConstVectorMap q(q_.data(k, 0), n), v(v_.data(k, 0), n);
  VectorMap q_next(q_.mutable_data(k + 1, 0), n), v_next(v_.mutable_data(k + 1, 0), n);
  if (environment_ == nullptr) {
    plant_.integrate(q, v, held_, q_next, v_next);
    return plant_.status(q_next, v_next);
  }
  const py::ssize_t size = state_.shape(1);
  double* state_next = state_.mutable_data() + (k + 1) * size;
  environment_->integrate(time(k), q, v, state_.data() + k * size, held_, q_next, v_next, state_next);
  const int status = plant_.status(q_next, v_next);
  if (status != kDiverged && !ConstVectorMap(state_next, size).allFinite()) return kDiverged;
  return status;
}

py::tuple ClosedLoop::run(py::ssize_t k_begin, py::ssize_t k_end) {
  if (k_begin < 0 || k_end < k_begin || k_end >= rows_) throw std::invalid_argument("run: rows out of range");
  for (py::ssize_t k = k_begin; k <= k_end; ++k) {
    if (environment_ != nullptr) observe(k);
    if (law_ != nullptr && k % control_steps_ == 0 && !control(k)) {
      return py::make_tuple(k, static_cast<int>(kNonFiniteCommand));
    }
    if (k == rows_ - 1) return py::make_tuple(k + 1, static_cast<int>(kFine));
    const int status = step(k);
    if (status == kOutsideLimits && record_outside_) {
      outside_.mutable_data()[k + 1] = 1.0;
    } else if (status != kFine) {
      return py::make_tuple(k + 1, status);
    }
  }
  return py::make_tuple(k_end + 1, static_cast<int>(kFine));
}

void bind_closed_loop(py::module_& module) {
  py::class_<ClosedLoop>(module, "ClosedLoop")
      .def(py::init<Plant&, py::ssize_t, double, Array, Array, Array, Array>(), py::arg("plant"),
           py::arg("control_steps"), py::arg("t0"), py::arg("q").noconvert(), py::arg("v").noconvert(),
           py::arg("tau").noconvert(), py::arg("tau_command").noconvert(), py::keep_alive<1, 2>())
      .def("set_law", &ClosedLoop::set_law, py::arg("law"), py::arg("telemetry").noconvert(),
           py::arg("torque_limit"), py::keep_alive<1, 2>())
      .def("set_environment", &ClosedLoop::set_environment, py::arg("environment"), py::arg("joint"),
           py::arg("rotation"), py::arg("translation"), py::arg("state").noconvert(),
           py::arg("ee_position").noconvert(), py::arg("ee_velocity").noconvert(), py::arg("wrench").noconvert(),
           py::arg("contact_force").noconvert(), py::arg("log").noconvert(), py::keep_alive<1, 2>())
      .def("record_outside", &ClosedLoop::record_outside, py::arg("outside").noconvert())
      .def("hold", &ClosedLoop::hold, py::arg("tau"))
      .def("observe", &ClosedLoop::observe, py::arg("k"))
      .def("run", &ClosedLoop::run, py::arg("k_begin"), py::arg("k_end"));
}

}  // namespace puma_native

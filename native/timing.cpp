// See timing.hpp.

#include "timing.hpp"

#include <chrono>
#include <stdexcept>

namespace puma_native {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point started) {
  return std::chrono::duration<double>(Clock::now() - started).count();
}

// Seconds per call of `calls` updates of `law` at the measurement (q [rad], v [rad/s],
// force [N], world axes), at the control instants times[0], times[1], ... in turn (the
// instants the law was prepared for; calls <= len(times)).
double law_update_seconds(Law& law, const Array& q, const Array& v, const Array& force, const Array& times,
                          py::ssize_t calls) {
  const int n = law.nv();
  if (calls < 1 || calls > times.size()) throw std::invalid_argument("calls must be between 1 and len(times)");
  const ConstVectorMap position(checked(q, n, "q"), n), velocity(checked(v, n, "v"), n);
  const Eigen::Vector3d sensed = Eigen::Map<const Eigen::Vector3d>(checked(force, 3, "force"));
  Vector tau(n), telemetry(law.telemetry_width());
  const double* instants = times.data();
  const Clock::time_point started = Clock::now();
  for (py::ssize_t m = 0; m < calls; ++m) law.update(m, instants[m], position, velocity, sensed, tau, telemetry.data());
  return seconds_since(started) / static_cast<double>(calls);
}

// Seconds per call of `calls` RNEA calls on `plant` at (q, v, a).
double rnea_seconds(Plant& plant, const Array& q, const Array& v, const Array& a, py::ssize_t calls) {
  if (calls < 1) throw std::invalid_argument("calls must be at least 1");
  const ConstVectorMap position = plant.map(q, "q"), velocity = plant.map(v, "v"), acceleration = plant.map(a, "a");
  double sink = 0.0;  // keeps the calls from being optimised away
  const Clock::time_point started = Clock::now();
  for (py::ssize_t i = 0; i < calls; ++i) sink += plant.rnea(position, velocity, acceleration)[0];
  const double elapsed = seconds_since(started);
  return sink == sink ? elapsed / static_cast<double>(calls) : elapsed;
}

}  // namespace

void bind_timing(py::module_& module) {
  module.def("law_update_seconds", &law_update_seconds, py::arg("law"), py::arg("q"), py::arg("v"), py::arg("force"),
             py::arg("times"), py::arg("calls"),
             "Seconds per compiled update of `law`, timed in the extension (benchmarks)");
  module.def("rnea_seconds", &rnea_seconds, py::arg("plant"), py::arg("q"), py::arg("v"), py::arg("a"),
             py::arg("calls"), "Seconds per RNEA call on `plant`, timed in the extension (benchmarks)");
}

}  // namespace puma_native

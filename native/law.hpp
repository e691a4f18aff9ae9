// A control law compiled: what the simulator's compiled loop calls at each control instant in
// place of a controller's Python update. Each law is the twin of one Python controller class
// (puma_control/controllers/), computes on the controller's own model (a Plant, which may
// differ from the simulated one), and equals the Python update in its arithmetic; the Python
// class stays the reference, and tests hold the two equal.
//
// Time-dependent inputs (references, desired forces) are sampled in Python at the run's
// control instants (the controller's prepare(times)) and handed over as arrays: update()
// receives the index m of the control instant, so the law does only the state-dependent
// arithmetic.

#pragma once

#include <Eigen/Core>

#include "plant.hpp"

namespace puma_native {

class Law {
 public:
  virtual ~Law() = default;
  // Joint velocities of the law's model (the loop checks it against the plant's).
  virtual int nv() const = 0;
  // Numbers per control instant that update() writes to its telemetry row; the Python side
  // names the columns (puma_control/simulation/compiled_law.py).
  virtual int telemetry_width() const = 0;
  // Restart the law's own state (estimates, filters, integrators, engagement) for a run whose
  // first measurement is (t0 [s], q [rad], v [rad/s], force [N], world axes), as the Python
  // reset does.
  virtual void reset(double t0, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force) = 0;
  // The command at control instant m (the m-th of prepare's times, t [s]) from the
  // measurement q [rad], v [rad/s] and the sensed contact force [N] (the force the tool
  // applies to the environment, world axes; zero without a sensor). Writes tau (nv) [N m] and
  // telemetry (telemetry_width() numbers).
  virtual void update(py::ssize_t m, double t, const ConstRef& q, const ConstRef& v, const Eigen::Vector3d& force,
                      Eigen::Ref<Vector> tau, double* telemetry) = 0;

  // Python check of one update: (tau, telemetry).
  py::tuple update_py(py::ssize_t m, double t, const Array& q, const Array& v, const Array& force);
  void reset_py(double t0, const Array& q, const Array& v, const Array& force);
};

// The Law base class in the module, for the laws' bindings to derive from.
void bind_law(py::module_& module);

}  // namespace puma_native

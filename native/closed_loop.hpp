// The simulator's closed loop compiled: a compiled control law (law.hpp) and the plant's
// integration step (plant.hpp) run over the rows of one run, writing the recorder's arrays in
// place (puma_control/simulation/native_law_loop.py drives it in chunks of rows, so that
// progress reports and Ctrl-C keep working between chunks).
//
// Row k is at time t0 + k dt [s]; rows that are multiples of control_steps are control rows,
// where the law's command (clipped to the torque limit, if any) becomes the torque held until
// the next control row (zero-order hold). With an environment (environment.hpp) each row
// also records the interaction (end-effector, wrenches, the sensed contact force, the
// elements' logs) and the step integrates y = [q, v, environment state]. The arithmetic is the Python loop's
// (puma_control/simulation/simulator.py), in its order, so the rows are the same.

#pragma once

#include <memory>

#include "environment.hpp"
#include "law.hpp"
#include "plant.hpp"

namespace puma_native {

// What a row of the loop ended with (puma_control/simulation/step_status.py for 1 and 2).
enum LoopStatus : int {
  kFine = 0,
  kDiverged = 1,          // the new state is not finite, or a joint is faster than the limit
  kOutsideLimits = 2,     // the new state is finite but a joint is outside its limits
  kNonFiniteCommand = 3,  // the law's command at the row is not finite (nothing recorded there)
};

class ClosedLoop {
 public:
  // plant: configured for the run (Plant::configure); q, v, tau, tau_command: the recorder's
  // (rows, nv) arrays, row 0 holding the start state; control_steps: integration steps per
  // control period; t0: time of row 0 [s].
  ClosedLoop(Plant& plant, py::ssize_t control_steps, double t0, Array q, Array v, Array tau, Array tau_command);

  // The law that computes the command at each control row; telemetry: (control rows,
  // law.telemetry_width()) array for its rows; torque_limit: nv limits [N m] (or no number:
  // no limit).
  void set_law(Law& law, Array telemetry, const Array& torque_limit);

  // The environment at the plant's end-effector frame (Plant::frame_on_joint: joint,
  // rotation (3, 3), translation (3) [m]); state: (rows, state_size) array, row 0 the initial
  // state; ee_position, ee_velocity (rows, 3) [m, m/s], wrench (rows, 6) [N, N m],
  // contact_force (rows, 3) [N] and log (rows, log_width): the recorder's interaction
  // columns, written at each row the loop reaches.
  void set_environment(const Environment& environment, py::ssize_t joint, const Array& rotation,
                       const Array& translation, Array state, Array ee_position, Array ee_velocity, Array wrench,
                       Array contact_force, Array log);

  // Joint limits in "warn" mode: a step to a state outside the limits no longer ends run();
  // it sets outside[row] = 1 instead (outside: one number per row, zero before), for the
  // caller to record the excursion.
  void record_outside(Array outside);

  // A law run in Python: its torque [N m], held from now on (run() without a law only steps).
  void hold(const Array& tau);

  // The interaction of row k, recorded (its sensed contact force is the next control's
  // input); run() observes each row it reaches itself, once.
  void observe(py::ssize_t k);

  // Rows k_begin..k_end: the interaction (with an environment), the law's command at each
  // control row (with a law), then the step to the next row (none after the last row).
  // Returns (the first row not finished, LoopStatus).
  py::tuple run(py::ssize_t k_begin, py::ssize_t k_end);

 private:
  bool control(py::ssize_t k);  // false if the command is not finite
  int step(py::ssize_t k);
  double time(py::ssize_t k) const;  // the Python loop's t0 + k * dt [s]

  Plant& plant_;
  Law* law_ = nullptr;
  py::ssize_t control_steps_, rows_, control_rows_;
  double t0_;
  Array q_, v_, tau_, tau_command_, telemetry_;
  Vector held_, command_, limit_;
  bool limited_ = false;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();  // the sensed contact force [N], world axes
  std::unique_ptr<EnvironmentStep> environment_;
  py::ssize_t observed_ = -1;  // the row whose interaction environment_ holds
  Array state_, ee_position_, ee_velocity_, wrench_, contact_force_, log_;
  Array outside_;
  bool record_outside_ = false;
};

void bind_closed_loop(py::module_& module);

}  // namespace puma_native

// puma_control._native: the simulator's compiled plant step and laws (see
// puma_control/simulation/native.py). Each translation unit registers its classes here.

#include "closed_loop.hpp"
#include "computed_torque_law.hpp"
#include "environment.hpp"
#include "law.hpp"
#include "plant.hpp"
#include "sliding_laws.hpp"
#include "task_space_laws.hpp"
#include "timing.hpp"

PYBIND11_MODULE(_native, module) {
  module.doc() = "The simulator's plant step and control laws on Pinocchio's algorithms, compiled "
                 "(see puma_control.simulation.native)";
  puma_native::bind_plant(module);
  puma_native::bind_law(module);
  puma_native::bind_timing(module);
  puma_native::bind_sliding_laws(module);
  puma_native::bind_environment(module);
  puma_native::bind_closed_loop(module);
  puma_native::bind_computed_torque_law(module);
  puma_native::bind_task_space_laws(module);
}

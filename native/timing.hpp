// Timing probes for benchmarks/bench_controllers.py: the cost of a compiled law's update and
// of one RNEA, both timed inside the extension, so that the ratio between them is free of the
// Python call overhead that neither pays inside the compiled loop.

#pragma once

#include "law.hpp"
#include "plant.hpp"

namespace puma_native {

void bind_timing(py::module_& module);

}  // namespace puma_native

// One sentence for a failed Status, for the edges (CLI, Python, logs): what
// failed, which rod, blade, servo or input, and by how much in mm or deg.
// Not real-time (it builds a std::string); the core itself returns values.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "swashplate/core/status.hpp"

namespace swashplate {

// `inputs` (optional) names the inputs for non_finite_input's index
// (1-based), e.g. {"pose (h)", "pose (alpha)", ...}.
std::string describe(const Status<double>& s, std::span<const std::string> inputs = {});
std::string describe(const Status<float>& s, std::span<const std::string> inputs = {});

}  // namespace swashplate

// The remaining uncertainty of a description's measured quantities, for the
// commands that deliver blade pitch through it (stack-fit, correction): the
// parameter file's [tolerance] table (docs/calibration.md; what `swash
// calibrate --out CAL.toml` leaves) and its report.
#pragma once

#include <string>
#include <vector>

#include "output.hpp"
#include "swashplate/analysis/tolerance.hpp"

namespace swash {

// The --params file's [tolerance] table as overrides (its kinds' defaults
// `d`); `found` says whether the file has one. A bad entry is a usage error
// naming FILE:LINE.
std::vector<swashplate::ToleranceOverride> file_tolerance_overrides(const swashplate::ToleranceDefaults& d,
                                                                    bool& found);

// Another setting's uncertainty beside the main one (stack-fit: the stack's
// defaults beside the best settings): its report and its own worst error.
struct OtherUncertainty {
  const swashplate::ToleranceReport* report = nullptr;  // none
  double error_max = -1;
};

// The report's "uncertainty" member: where the tolerances came from, the
// 2-sigma blade pitch by RSS and Monte Carlo (max over the points), the worst
// case, the three quantities that dominate, the exact mixer's servo angles'
// 2 sigma; `error_max` (rad, the command's own worst error; < 0: none) with
// the larger 2 sigma added as `bound`; with `defaults`, the same members
// (without the source) for the defaults in "defaults".
void uncertainty_json(Json& w, const swashplate::ToleranceReport& r, const std::string& source, double error_max,
                      OtherUncertainty defaults = {});
// The same as lines for people (deg), each ending in a newline.
std::string uncertainty_lines(const swashplate::ToleranceReport& r, const std::string& source, double error_max,
                              OtherUncertainty defaults = {});

}  // namespace swash

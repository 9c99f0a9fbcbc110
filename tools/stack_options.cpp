// The options of the commands that drive a flight stack (stack_options.hpp).
#include "stack_options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "swashplate/io/read_file.hpp"
#include "swashplate/stacks/registry.hpp"

namespace swash {

namespace sw = swashplate;

void add_stack_option(CLI::App& sub, StackOption& s, bool required) {
  CLI::Option* o = sub.add_option("--stack", s.name, "the flight stack: " + sw::stacks::stack_names());
  if (required) o->required();
}

sw::FlightStack parse_stack(const StackOption& s) {
  sw::FlightStack out;
  if (!sw::parse_flight_stack(s.name, out))
    usage_error("--stack: expected " + sw::stacks::stack_names() + ", got '" + printable(s.name) + "'");
  return out;
}

void add_calibration_options(Options& o, CalibrationOption& c) {
  o.number("--us-per-rad", c.calibration.us_per_rad, "servo calibration: pulse change per radian of arm", "us/rad",
           {0, 1e6, true})
      .number("--center-us", c.calibration.centre_us, "servo calibration: the pulse at arm angle 0", "us", {0, 1e5});
}

sw::stacks::Calibrations calibrations(const CalibrationOption& c) {
  sw::stacks::Calibrations cal;
  cal.fill(c.calibration);
  return cal;
}

void calibration_json(Json& w, const CalibrationOption& c) {
  w.object("calibration", [&] {
    w.field("center_us", c.calibration.centre_us).field("us_per_rad", c.calibration.us_per_rad);
  });
}

namespace {

// Whether a line of the text starts (after blanks) with `word`.
bool has_line_starting(std::string_view text, std::string_view word) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    const std::size_t a = line.find_first_not_of(" \t");
    if (a != std::string_view::npos && line.substr(a).starts_with(word)) return true;
    pos = nl + 1;
  }
  return false;
}

// The settings of the text by the stack's own parser.
sw::stacks::Settings parse_settings(sw::FlightStack s, std::string_view text) {
  switch (s) {
    case sw::FlightStack::ardupilot: return sw::stacks::ardupilot::parse_param_file(text);
    case sw::FlightStack::px4:
      return has_line_starting(text, "param set") ? sw::stacks::px4::parse_param_set(text)
                                                  : sw::stacks::px4::parse_qgc_params(text);
    case sw::FlightStack::rotorflight: return sw::stacks::rotorflight::parse_cli(text);
  }
  return {};
}

// The wiring comment "# wiring: stack output 1->servo K1 2->servo K2 ...":
// `perm` gets K - 1 per output; false without one. A malformed comment (an
// output out of order, a servo out of 1..servos or given twice, a count other
// than servos) is a usage error `where`:LINE.
bool wiring_comment(std::string_view text, int servos, const std::string& where, std::array<int, 4>& perm) {
  const std::string_view head = "# wiring: stack output";
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.starts_with(head)) continue;
    const std::string at = where + ":" + std::to_string(line_no) + ": ";
    std::vector<std::string> words;
    std::string w;
    for (char ch : line.substr(head.size()) ) {
      if (std::isspace(static_cast<unsigned char>(ch))) {
        if (!w.empty()) words.push_back(w), w.clear();
      } else {
        w += ch;
      }
    }
    if (!w.empty()) words.push_back(w);
    // Pairs "J->servo" "K".
    const std::string expected = "expected 'J->servo K' for each of the " + std::to_string(servos) + " outputs";
    if (int(words.size()) != 2 * servos) usage_error(at + "wiring: " + expected);
    std::array<bool, 4> used{};
    for (int j = 0; j < servos; ++j) {
      const std::string& a = words[std::size_t(2 * j)];
      const std::string& b = words[std::size_t(2 * j + 1)];
      if (a != std::to_string(j + 1) + "->servo" || b.size() != 1 || b[0] < '1' || b[0] > char('0' + servos))
        usage_error(at + "wiring: " + expected + ", got '" + printable(a + " " + b) + "'");
      const int k = b[0] - '1';
      if (used[std::size_t(k)]) usage_error(at + "wiring: servo " + b + " driven by two outputs");
      used[std::size_t(k)] = true;
      perm[std::size_t(j)] = k;
    }
    return true;
  }
  return false;
}

}  // namespace

sw::StackSetup read_stack_settings(const std::string& what, const std::string& path, const sw::StackSetup& base,
                                   int servos) {
  const std::string where = what + ": " + printable(path);
  std::string text, err;
  if (!sw::read_regular_file(path, std::size_t(1) << 20, text, err)) usage_error(where + ": " + err);
  sw::StackSetup s = base;
  try {
    const sw::stacks::Settings settings = parse_settings(base.stack(), text);
    if (settings.empty())
      usage_error(where + ": no " + std::string(sw::stacks::label(base.stack())) + " settings in the file");
    std::visit([&](auto& p) { p = from_settings(settings, p); }, s.params);
  } catch (const std::invalid_argument& e) {
    usage_error(where + ": " + e.what());
  }
  const int outputs = std::visit([](const auto& p) { return layout(p).count; }, s.params);
  if (outputs != servos)
    usage_error(where + ": these settings drive " + std::to_string(outputs) + " servos, the mechanism has " +
                std::to_string(servos));
  s.servo_count = servos;
  wiring_comment(text, servos, where, s.servo_of_output);
  return s;
}

}  // namespace swash

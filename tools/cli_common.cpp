// Shared parsing, status description and model of the swash subcommands.
#include "cli_common.hpp"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace swash {

using swashplate::Error;

void usage_error(const std::string& message) { throw Failure(exit_usage, message); }

std::string printable(std::string_view token) {
  constexpr std::size_t max_len = 40;
  std::string out;
  for (const char c : token.substr(0, max_len)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  if (token.size() > max_len) out += "...";
  return out;
}

double parse_number(std::string_view what, std::string_view token) {
  std::string_view t = token;
  // from_chars takes no leading '+', a user may well write one.
  if (t.size() > 1 && t.front() == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  double v = 0;
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, v, std::chars_format::general);
  const std::string got = "'" + printable(token) + "'";
  if (t.empty() || ec == std::errc::invalid_argument || ptr != end)
    usage_error(std::string(what) + ": expected a number, got " + got);
  if (ec == std::errc::result_out_of_range)
    usage_error(std::string(what) + ": number out of range, got " + got);
  if (!std::isfinite(v)) usage_error(std::string(what) + ": expected a finite number, got " + got);
  return v;
}

std::vector<double> parse_list(std::string_view what, std::string_view token, std::size_t count) {
  std::vector<std::string_view> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = token.find(',', start);
    items.push_back(token.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (items.size() != count)
    usage_error(std::string(what) + ": expected " + std::to_string(count) + " comma-separated numbers, got " +
                std::to_string(items.size()) + " in '" + printable(token) + "'");
  std::vector<double> out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out.push_back(parse_number(std::string(what) + " (item " + std::to_string(i + 1) + ")", items[i]));
  return out;
}

swashplate::Variant parse_model(std::string_view token) {
  if (token == "exact") return swashplate::Variant::exact;
  if (token == "paper") return swashplate::Variant::paper;
  usage_error("--model: unknown model '" + printable(token) + "' (expected exact or paper)");
}

const char* model_name(swashplate::Variant v) { return v == swashplate::Variant::paper ? "paper" : "exact"; }

void add_model_option(CLI::App& sub, std::string& text) {
  text = "exact";
  sub.add_option("--model", text,
                 "rotating-submodule closure: exact (3-D, default) or paper (planar, eq. 24)")
      ->type_name("exact|paper")
      ->capture_default_str();
}

namespace {

std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g mm", std::abs(metres) * 1e3);
  return buf;
}

// The core's signed rod mismatch (status.hpp): > 0 too long, < 0 too short.
std::string too(double metres) {
  if (!(std::abs(metres) > 0) || !std::isfinite(metres)) return "";
  return std::string(metres > 0 ? ", too long by " : ", too short by ") + mm(metres);
}

std::string general(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

const char* command_input(int index) {
  switch (index) {
    case 1: return "collective (theta_0)";
    case 2: return "az0 (theta_az0)";
    case 3: return "az90 (theta_az90)";
  }
  return "a pitch input";
}

}  // namespace

std::string describe(const swashplate::Status<double>& s) {
  std::string m = swashplate::to_string(s.error);
  const std::string i = std::to_string(int(s.index));
  switch (s.error) {
    case Error::none:
    case Error::invalid_model:
    case Error::invalid_argument:
    case Error::degenerate:
    case Error::non_finite_result:
      break;
    case Error::non_finite_input:
      if (s.index > 0) m += ": input " + i;
      break;
    case Error::lower_rod_unreachable:
      m += ": rod " + i + " (B" + i + "C" + i + ") cannot span to its rocker circle" + too(s.amount);
      break;
    case Error::upper_rod_unreachable:
      m += ": the rod of blade " + i + " (D" + i + "E" + i + ") cannot span to its pitch-horn circle" + too(s.amount);
      break;
    case Error::command_unreachable:
      m += std::string(": ") + command_input(s.index) + " is out of reach: no pose puts the upper rod on its pitch-horn circle" +
           too(s.amount);
      break;
    case Error::rocker_singular:
      m += ": rocker " + i + " (|cos| = " + general(s.amount) + ")";
      break;
    case Error::plate_singular:
      m += ": condition estimate " + general(s.amount);
      break;
    case Error::blade_singular:
      m += ": blade " + i;
      break;
    case Error::command_off_branch:
      m += std::string(": ") + command_input(s.index) +
           " would put that blade's horn past its dead point (the other assembly mode of the blade loop)";
      break;
    case Error::servo_travel_exceeded: {
      char buf[96];
      std::snprintf(buf, sizeof buf, ": servo %s would need %.3g deg %s its travel", i.c_str(),
                    std::abs(s.amount) * 180 / 3.14159265358979323846, s.amount > 0 ? "beyond the top of" : "below the bottom of");
      m += buf;
      break;
    }
    case Error::not_converged:
      if (std::isfinite(s.amount) && s.amount < 1.0) m += ": residual " + mm(s.amount);
      else m += ": diverged";
      break;
  }
  return m;
}

int exit_code(Error e) {
  switch (e) {
    case Error::none: return exit_ok;
    case Error::non_finite_input:
    case Error::invalid_argument:
    case Error::invalid_model:
      return exit_usage;
    default:
      return exit_unreachable;
  }
}

void check(const swashplate::Status<double>& s) {
  if (!s.ok()) throw Failure(exit_code(s.error), describe(s));
}

const swashplate::Params& params() {
  static const swashplate::Params p = swashplate::Params::table1();
  return p;
}

const swashplate::Model<double>& model() {
  static const swashplate::Model<double> m{params()};
  return m;
}

}  // namespace swash

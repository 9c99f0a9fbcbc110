// Shared parsing, status description and model of the swash subcommands.
#include "cli_common.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "swashplate/params_file.hpp"
#include "swashplate/parse.hpp"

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
  double v = 0;
  swashplate::NumberError why;
  if (swashplate::parse_number(token, v, why)) return v;
  const std::string got = "'" + printable(token) + "'";
  switch (why) {
    case swashplate::NumberError::out_of_range:
      usage_error(std::string(what) + ": number out of range, got " + got);
    case swashplate::NumberError::not_finite:
      usage_error(std::string(what) + ": expected a finite number, got " + got);
    default:
      usage_error(std::string(what) + ": expected a number, got " + got);
  }
}

std::vector<double> parse_list(std::string_view what, std::string_view token, std::size_t count) {
  std::vector<double> out(count);
  std::string why;
  if (!swashplate::parse_list(token, int(count), out.data(), why)) usage_error(std::string(what) + ": " + why);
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

namespace {

// The mechanism of this run: Table 1 until load_params() replaces it.
struct Mechanism {
  std::string file;
  swashplate::Params params = swashplate::Params::table1();
  std::unique_ptr<swashplate::Model<double>> model;
};

Mechanism& mechanism() {
  static Mechanism m;
  return m;
}

}  // namespace

void load_params(const std::string& path) {
  swashplate::Params p = swashplate::Params::table1();
  swashplate::ParamsFileError err;
  // Strict: a parameter file is the complete description of a mechanism, a
  // forgotten key must not silently become Table 1's value.
  if (!swashplate::read_params_file(path, p, err)) throw Failure(exit_usage, err.what());
  Mechanism& m = mechanism();
  m.file = path;
  m.params = p;
  m.model.reset();
}

const std::string& params_file() { return mechanism().file; }

const swashplate::Params& params() { return mechanism().params; }

const swashplate::Model<double>& model() {
  Mechanism& m = mechanism();
  if (!m.model) m.model = std::make_unique<swashplate::Model<double>>(m.params);
  return *m.model;
}

void add_common_options(Registry& registry, std::string& params_path) {
  for (Command& cmd : registry) {
    if (cmd.app->get_option_no_throw("--params") != nullptr) continue;  // a command that has its own
    cmd.app
        ->add_option("--params", params_path,
                     "mechanism parameter file (TOML, SI units; every key required, see `swash params "
                     "--default`); default: Table 1 of the paper")
        ->type_name("FILE");
  }
}

}  // namespace swash

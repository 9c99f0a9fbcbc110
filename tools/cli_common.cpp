// Shared parsing, status description and mechanism of the swash subcommands.
#include "cli_common.hpp"

#include "swashplate/io/describe.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "swashplate/io/params_file.hpp"
#include "swashplate/io/parse.hpp"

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

int exit_code(Error e) {
  if (e == Error::none) return exit_ok;
  return swashplate::error_class(e) == swashplate::ErrorClass::input ? exit_usage : exit_unreachable;
}

void check(const swashplate::Status<double>& s) {
  if (!s.ok()) throw Failure(exit_code(s.error), swashplate::describe(s));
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

// Shared parsing, status description and mechanism of the swash subcommands.
#include "cli_common.hpp"

#include "swashplate/io/describe.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "swashplate/io/params_file.hpp"
#include "swashplate/io/numbers.hpp"
#include "swashplate/io/templates.hpp"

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

void check(const swashplate::Outcome& o) {
  if (o.ok()) return;
  if (o.why.empty()) check(o.status);
  throw Failure(exit_code(o.status.error), o.why);
}

namespace {

// The mechanism of this run: Table 1 until load_params() or load_template() replaces it.
struct Mechanism {
  std::string file, template_name;
  swashplate::Params params = swashplate::Params::table1();
  std::unique_ptr<swashplate::Model<double>> model;
};

Mechanism& mechanism() {
  static Mechanism m;
  return m;
}

}  // namespace

namespace {

struct Warnings {
  std::vector<std::string> all;
  std::size_t params_begin = 0, params_end = 0;  // the --params FILE's, in `all`
};

Warnings& warning_list() {
  static Warnings w;
  return w;
}

}  // namespace

void add_warning(const std::string& text) { warning_list().all.push_back(text); }
const std::vector<std::string>& warnings() { return warning_list().all; }

void clear_params_warnings() {
  Warnings& w = warning_list();
  w.all.erase(w.all.begin() + std::ptrdiff_t(w.params_begin), w.all.begin() + std::ptrdiff_t(w.params_end));
  w.params_end = w.params_begin;
}

void load_params(const std::string& path) {
  swashplate::Params p = swashplate::Params::table1();
  std::vector<swashplate::ParamsFileError> errors, found;
  // Strict: a parameter file is the complete description of a mechanism, a
  // forgotten key must not silently become Table 1's value.
  if (!swashplate::read_params_file(path, p, errors, &found))
    throw Failure(exit_usage, errors.empty() ? path + ": unknown error" : errors.front().what());
  // A file read again (params --check FILE after --params) replaces its warnings.
  clear_params_warnings();
  Warnings& w = warning_list();
  w.params_begin = w.all.size();
  for (const swashplate::ParamsFileError& f : found) w.all.push_back(f.what());
  w.params_end = w.all.size();
  Mechanism& m = mechanism();
  m.file = path;
  m.template_name.clear();
  m.params = p;
  m.model.reset();
}

void load_template(const std::string& name) {
  swashplate::Params p{swashplate::ParamsNoInit{}};
  if (!swashplate::mechanism_template(name, p)) {
    std::string known;
    for (const swashplate::MechanismTemplate& t : swashplate::mechanism_templates())
      known += (known.empty() ? "" : ", ") + std::string(t.name);
    usage_error("--template: unknown template '" + printable(name) + "' (expected one of: " + known + ")");
  }
  Mechanism& m = mechanism();
  m.file.clear();
  m.template_name = name;
  m.params = p;
  m.model.reset();
}

const std::string& params_file() { return mechanism().file; }
const std::string& template_name() { return mechanism().template_name; }

std::string mechanism_label() {
  const Mechanism& m = mechanism();
  if (!m.file.empty()) return m.file;
  if (!m.template_name.empty()) return "template " + m.template_name;
  return "Table 1";
}

void check_closure(swashplate::Closure c) {
  if (c == swashplate::Closure::paper && !model().rotor.paper_topology)
    usage_error("--closure paper: " + std::string(swashplate::error_meaning(swashplate::Error::closure_unsupported)));
}

void require_mass_data() {
  if (!params().has_mass_data)
    usage_error(mechanism_label() + ": " + std::string(swashplate::error_meaning(swashplate::Error::no_mass_data)));
}

const swashplate::Params& params() { return mechanism().params; }

const swashplate::Model<double>& model() {
  Mechanism& m = mechanism();
  if (!m.model) m.model = std::make_unique<swashplate::Model<double>>(m.params);
  return *m.model;
}

void add_common_options(Registry& registry, CommonOptions& common) {
  for (Command& cmd : registry) {
    CLI::Option* file = cmd.app->get_option_no_throw("--params");
    if (file == nullptr)  // a command may have its own
      file = cmd.app
                 ->add_option("--params", common.params_path,
                              "mechanism parameter file (TOML, SI units or unit strings; see docs/params.md and "
                              "`swash params --default`); default: Table 1 of the paper")
                 ->type_name("FILE");
    if (cmd.app->get_option_no_throw("--template") == nullptr) {
      CLI::Option* tpl = cmd.app
                             ->add_option("--template", common.template_name,
                                          "a named mechanism instead of a file (`swash params --list`): table1, "
                                          "h3-120, h3-135, h3-140, h3-90, h4-90, h4-45")
                             ->type_name("NAME");
      tpl->excludes(file);
    }
  }
}

void load_mechanism(const CLI::App& command, const CommonOptions& common) {
  if (const CLI::Option* p = command.get_option_no_throw("--params"); p != nullptr && p->count() > 0)
    load_params(common.params_path);
  else if (const CLI::Option* t = command.get_option_no_throw("--template"); t != nullptr && t->count() > 0)
    load_template(common.template_name);
}

}  // namespace swash

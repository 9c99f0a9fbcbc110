// params: the mechanism parameter files of docs/params.md.
//   swash params --default         the commented template (Table 1), TOML
//   swash params --check FILE      {"ok":true}, or exit 2 naming file:line:col: key
//   swash params --show [FILE]     the parsed values as JSON (SI); Table 1 without a file
// FILE may also be given as --params FILE, the option every command has.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/params_schema.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

struct ParamsOptions {
  bool print_default = false, check = false, show = false;
  std::string file;
};

// The keys of one table of the file, in file order.
void table_json(Json& w, const sw::Params& p, std::string_view table) {
  for (const sw::ParamKey& k : sw::param_keys()) {
    if (k.table != table) continue;
    w.key(k.name);
    if (k.size == 1) {
      w.value(k.get(p));
      continue;
    }
    w.array([&] {
      for (int e = 0; e < k.size; ++e) w.value(k.get(p, e));
    });
  }
}

// One JSON object per table of the file, "mass.*" nested under "mass": the
// same shape as the TOML.
std::string params_json(const sw::Params& p) {
  Json w;
  w.object([&] {
    table_json(w, p, "");
    std::string_view group;  // the parent being filled ("mass"), empty when none
    for (const sw::ParamTable& t : sw::param_tables()) {
      const std::size_t dot = t.name.find('.');
      const std::string_view parent = dot == std::string_view::npos ? std::string_view() : t.name.substr(0, dot);
      if (parent != group && !group.empty()) w.end_object();
      if (parent != group && !parent.empty()) w.key(parent).begin_object();
      group = parent;
      w.object(t.name.substr(dot == std::string_view::npos ? 0 : dot + 1), [&] { table_json(w, p, t.name); });
    }
    if (!group.empty()) w.end_object();
  });
  return w.take();
}

}  // namespace

void register_params(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* sub = root.add_subcommand(
      "params", "Mechanism parameter files (TOML, docs/params.md): print the template, check or show a file");
  CLI::Option* def = sub->add_flag("--default", o->print_default,
                                   "print the commented template: Table 1 of the paper, every key with its unit");
  CLI::Option* check = sub->add_flag("--check", o->check, "check FILE: {\"ok\":true}, or exit 2 naming the line and key");
  CLI::Option* show = sub->add_flag("--show", o->show, "print the values of FILE (Table 1 without one) as JSON, SI units");
  def->excludes(check)->excludes(show);
  check->excludes(show);
  sub->add_option("file", o->file, "the parameter file (for --check and --show; or give it as --params FILE)")
      ->type_name("FILE");
  // The request is checked before main() reads --params FILE, so that a
  // contradiction is refused whatever the files hold.
  auto request = [o, sub] {
    const bool has_file = sub->get_option("file")->count() > 0;  // "" too: then it cannot be opened
    const bool has_params = sub->get_option("--params")->count() > 0;
    if (!o->print_default && !o->check && !o->show)
      usage_error("expected one of --default, --check FILE, --show [FILE]");
    if (o->print_default && (has_file || has_params)) usage_error("--default prints Table 1's template and takes no file");
    if (has_file && has_params) usage_error("give the file once: as FILE or as --params FILE");
    if (o->check && !has_file && !has_params) usage_error("--check: expected a FILE to check");
  };
  registry.push_back({sub,
                      [o, sub] {
                        if (o->print_default) {
                          std::string t = sw::params_to_toml(sw::Params::table1());
                          t.pop_back();  // main() adds the final newline
                          return t;
                        }
                        // main() has already read --params FILE into params(); a
                        // positional FILE is read the same way (strict).
                        if (sub->get_option("file")->count() > 0) load_params(o->file);
                        if (!o->check) return params_json(params());
                        Json w;
                        w.object([&] { w.field("ok", true); });
                        return w.take();
                      },
                      request});
}

}  // namespace swash

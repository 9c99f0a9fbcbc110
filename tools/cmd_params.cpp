// params: the mechanism parameter files of docs/params.md.
//   swash params --default         the commented parameter file (Table 1, or --template NAME), TOML
//   swash params --list            the templates, JSON
//   swash params --check FILE      {"ok":true,"warnings":[...]}, or exit 2 naming file:line:col: key
//                                  (--strict: a plausibility warning is an error)
//   swash params --show [FILE]     the parsed values as JSON (SI); Table 1 without a file
//   swash params --expand [FILE]   the file (or template) in the vector form, TOML
//   swash params --measured [FILE] the file (or template) in the measured form, TOML, where it has one
//   swash params --summary [FILE]  the mechanism for people: azimuths (ours and the stacks'), phi_ref, rod
//                                  angles, travel margins, the plate's height range, the nearest template
// FILE may also be given as --params FILE, the option every command has.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/params_schema.hpp"
#include "swashplate/io/summary.hpp"
#include "swashplate/io/templates.hpp"
#include "swashplate/io/validate.hpp"

namespace swash {

namespace sw = swashplate;

namespace {

struct ParamsOptions {
  bool print_default = false, check = false, show = false, list = false, strict = false;
  bool expand = false, measured = false, summary = false;
  std::string file, format = "text";
};

// --summary --format json: the summary's numbers in SI units and radians.
std::string summary_json(const sw::MechanismSummary& s, const std::string& name) {
  Json w;
  w.object([&] {
    w.field("command", "params").field("mechanism", name);
    w.field("azimuth_sense", "azimuth and rotorflight_azimuth: counter-clockwise from the nose seen from above; "
                             "ardupilot_pos and px4_angle: clockwise from the nose");
    w.field("servo_count", s.servo_count).field("blades", s.blades).field("rotation", s.clockwise ? "cw" : "ccw");
    w.array("servos", [&] {
      for (int i = 0; i < s.servo_count; ++i) {
        const sw::ServoSummary& v = s.servo[i];
        w.object([&] {
          w.field("azimuth", v.azimuth).field("ardupilot_pos", v.ardupilot_pos).field("px4_angle", v.px4_angle);
          if (v.rotorflight_servo > 0)
            w.field("rotorflight_servo", v.rotorflight_servo).field("rotorflight_azimuth", v.rotorflight_azimuth);
          w.field("phi_ref", v.phi_ref).field("rod_tilt", v.rod_tilt).field("arm_rod_angle", v.arm_rod_angle);
          w.field("travel_below", v.travel_below).field("travel_above", v.travel_above);
        });
      }
    });
    w.field("design_collective", s.design_collective).field("blade_azimuth", s.blade_azimuth);
    w.field("height_min", s.height_min).field("height_max", s.height_max);
    w.field("height_min_servo", s.height_min_servo).field("height_max_servo", s.height_max_servo);
    w.field("nearest_template", s.nearest_template).field("nearest_rms", s.nearest_rms);
    w.key("rotorflight");
    if (s.rotorflight_type.empty()) {
      w.null();
    } else {
      w.object([&] {
        w.field("swash_type", s.rotorflight_type).field("mismatch", s.rotorflight_mismatch);
        w.field("pitch_flip", s.rotorflight_pitch_flip).field("roll_flip", s.rotorflight_roll_flip);
      });
    }
  });
  return w.take();
}

// The values of the keys of one table ("", "plate", "servo", "rotor",
// "rotor.blade") for servo `servo` (0-based, servo keys only).
void table_json(Json& w, const sw::Params& p, std::string_view table, int servo = 0) {
  for (const sw::ParamKeyInfo& k : sw::param_keys()) {
    if (k.table != table || (k.mass_data && !p.has_mass_data)) continue;
    switch (k.kind) {
      case sw::ParamKind::tables: continue;  // the [[servo]] array, written by the caller
      case sw::ParamKind::count: w.field(k.name, sw::param_count(p, k.key)); continue;
      case sw::ParamKind::choice:
        w.field(k.name, sw::param_choices(k.key)[std::size_t(sw::param_choice(p, k.key))]);
        continue;
      case sw::ParamKind::number: w.field(k.name, sw::param_value(p, k.key, servo, 0)); continue;
      case sw::ParamKind::vector:
      case sw::ParamKind::range:
        w.array(k.name, [&] {
          for (int j = 0; j < k.size(); ++j) w.value(sw::param_value(p, k.key, servo, j));
        });
        continue;
    }
  }
}

// The description as JSON in the shape of the TOML file (SI units):
// {"gravity", "plate": {...}, "servo": [{...}, ...], "rotor": {..., "blade": {...}}},
// plus "mass_data" (false for a kinematic-only description).
std::string params_json(const sw::Params& p) {
  Json w;
  w.object([&] {
    w.field("mass_data", p.has_mass_data);
    table_json(w, p, "");
    w.object("plate", [&] { table_json(w, p, "plate"); });
    w.array("servo", [&] {
      for (int i = 0; i < p.servo_count; ++i) w.object([&] { table_json(w, p, "servo", i); });
    });
    w.object("rotor", [&] {
      table_json(w, p, "rotor");
      w.object("blade", [&] { table_json(w, p, "rotor.blade"); });
    });
  });
  return w.take();
}

// Every template: name, summary, the stack names and the servo azimuths (rad).
std::string templates_json() {
  Json w;
  w.object([&] {
    w.array("templates", [&] {
      for (const sw::MechanismTemplate& t : sw::mechanism_templates()) {
        const sw::Params p = t.build();
        w.object([&] {
          w.field("name", t.name).field("summary", t.summary).field("stack_names", t.stack_names);
          w.field("servo_count", p.servo_count).field("blades", p.rotor.blades);
          w.array("servo_azimuths", [&] {
            for (int i = 0; i < p.servo_count; ++i) w.value(sw::servo_azimuth(p, i));
          });
        });
      }
    });
  });
  return w.take();
}

// The commented TOML of a description, with a header naming where it came
// from: the vector form, or the measured form when `measured` is given.
std::string toml_of(const sw::Params& p, const std::string& name, const sw::MeasuredParams* measured = nullptr) {
  std::string header = "Mechanism: " + name + ".";
  if (!measured) header += " SI units unless a value is a string with its unit.";
  std::string base = name.substr(name.find(' ') + 1);
  base = base.substr(0, base.find(','));
  if (const sw::MechanismTemplate* t = sw::find_mechanism_template(base))
    header += "\n" + std::string(t->summary) + "\nFlight stacks: " + std::string(t->stack_names);
  std::string text = measured ? sw::measured_to_toml(*measured, true, header) : sw::params_to_toml(p, true, header);
  text.pop_back();  // main() adds the final newline
  return text;
}

// The mechanism in the measured form: a template's own, else measure() of
// the vectors (exit 2 naming the vector that has none).
sw::MeasuredParams measured_of(const sw::Params& p) {
  if (params_file().empty()) {
    const sw::MechanismTemplate* t = sw::find_mechanism_template(template_name().empty() ? "table1" : template_name());
    if (t && t->written_measured) return t->measured();
  }
  sw::MeasuredParams m;
  sw::MeasuredError e;
  if (!sw::measure(p, m, e)) usage_error("--measured: " + e.key + ": " + e.message);
  return m;
}

}  // namespace

void register_params(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* sub = root.add_subcommand(
      "params", "Mechanism parameter files (TOML, docs/params.md): print a template, list them, check or show a file");
  CLI::Option* def = sub->add_flag("--default", o->print_default,
                                   "print the commented parameter file of the mechanism: Table 1 of the paper, or "
                                   "the --template NAME");
  CLI::Option* list = sub->add_flag("--list", o->list, "list the templates (JSON: name, summary, flight-stack names, "
                                                       "servo azimuths)");
  CLI::Option* check = sub->add_flag("--check", o->check, "check FILE: {\"ok\":true,\"warnings\":[...]}, or exit 2 "
                                                          "naming the line and key");
  CLI::Option* show = sub->add_flag("--show", o->show, "print the values of FILE (Table 1 or the template without "
                                                       "one) as JSON, SI units");
  CLI::Option* strict = sub->add_flag("--strict", o->strict, "with --check: implausible values (a length above 1 m, "
                                                             "a mass above 10 kg, an inertia far above m L^2, an angle "
                                                             "beyond its plausible range, ...) are errors, not warnings");
  CLI::Option* expand = sub->add_flag("--expand", o->expand, "print FILE (or the template) in the vector form: "
                                                             "the vectors its measured keys stand for, TOML");
  CLI::Option* measured = sub->add_flag("--measured", o->measured, "print FILE (or the template) in the measured "
                                                                   "form (mm, deg), TOML, where its vectors allow it");
  CLI::Option* summary = sub->add_flag("--summary", o->summary, "describe FILE (or the template) for people: degrees "
                                                               "and mm, text (or --format json: SI, radians)");
  CLI::Option* format = sub->add_option("--format", o->format, "with --summary: text (default) or json")
                            ->check(CLI::IsMember({"text", "json"}));
  format->needs(summary);
  def->excludes(check)->excludes(show)->excludes(list)->excludes(expand)->excludes(measured)->excludes(summary);
  check->excludes(show)->excludes(list)->excludes(expand)->excludes(measured)->excludes(summary);
  show->excludes(list)->excludes(expand)->excludes(measured)->excludes(summary);
  list->excludes(expand)->excludes(measured)->excludes(summary);
  expand->excludes(measured)->excludes(summary);
  measured->excludes(summary);
  strict->needs(check);
  sub->add_option("file", o->file, "the parameter file (for --check and --show; or give it as --params FILE)")
      ->type_name("FILE");
  // The request is checked before main() reads --params FILE, so that a
  // contradiction is refused whatever the files hold.
  auto request = [o, sub] {
    const bool has_file = sub->get_option("file")->count() > 0;  // "" too: then it cannot be opened
    const bool has_params = sub->get_option("--params")->count() > 0;
    const bool has_template = sub->get_option("--template")->count() > 0;
    if (!o->print_default && !o->check && !o->show && !o->list && !o->expand && !o->measured && !o->summary)
      usage_error("expected one of --default, --list, --check FILE, --show [FILE], --expand [FILE], --measured [FILE], "
                  "--summary [FILE]");
    if ((o->print_default || o->list) && (has_file || has_params))
      usage_error(std::string(o->list ? "--list" : "--default") + " takes no file");
    if (o->list && has_template) usage_error("--list takes no --template");
    if (has_file && (has_params || has_template)) usage_error("give the mechanism once: as FILE, --params FILE or --template NAME");
    if (o->check && !has_file && !has_params) usage_error("--check: expected a FILE to check");
  };
  registry.push_back({sub,
                      [o, sub] {
                        if (o->list) return templates_json();
                        if (o->print_default) {
                          const std::string name = template_name().empty() ? std::string("table1") : template_name();
                          const sw::MechanismTemplate* t = sw::find_mechanism_template(name);
                          if (t && t->written_measured) {
                            const sw::MeasuredParams m = t->measured();
                            return toml_of(params(), "template " + name, &m);
                          }
                          return toml_of(params(), "template " + name);
                        }
                        // main() has already read --params FILE into params(); a
                        // positional FILE is read the same way (strict).
                        if (sub->get_option("file")->count() > 0) load_params(o->file);
                        if (o->summary) {
                          sw::MechanismSummary s;
                          std::string why;
                          if (!sw::summarise(params(), s, why)) usage_error("--summary: " + why);
                          if (o->format == "json") return summary_json(s, mechanism_label());
                          std::string text = sw::summary_text(s, mechanism_label());
                          text.pop_back();  // main() adds the final newline
                          return text;
                        }
                        if (o->expand || o->measured) {
                          const std::string name = params_file().empty()
                                                       ? "template " + (template_name().empty() ? std::string("table1")
                                                                                                : template_name())
                                                       : params_file();
                          if (o->expand) return toml_of(params(), name + ", in the vector form");
                          const sw::MeasuredParams m = measured_of(params());
                          return toml_of(params(), name + ", in the measured form", &m);
                        }
                        if (!o->check) return params_json(params());
                        // Plausibility: the values are possible but look like a unit slip.
                        // --check reports them in its output, not again on stderr: the
                        // reader's (a near-unit axis normalised) and plausibility's.
                        clear_params_warnings();
                        std::vector<sw::ParamMessage> warnings;
                        {
                          sw::Params again{sw::ParamsNoInit{}};
                          std::vector<sw::ParamsFileError> errors, found;
                          if (sw::read_params_file(params_file(), again, errors, &found))
                            for (const sw::ParamsFileError& w : found) warnings.push_back({w.key, w.message});
                          else
                            warnings = sw::plausibility(params());
                        }
                        if (o->strict && !warnings.empty())
                          usage_error(params_file() + ": " + warnings.front().key + ": " + warnings.front().message +
                                      (warnings.size() > 1 ? " (and " + std::to_string(warnings.size() - 1) +
                                                                 " more; without --strict they are warnings)"
                                                           : " (without --strict, a warning)"));
                        Json w;
                        w.object([&] {
                          w.field("ok", true).field("mass_data", params().has_mass_data);
                          w.field("servo_count", params().servo_count).field("blades", params().rotor.blades);
                          w.array("warnings", [&] {
                            for (const sw::ParamMessage& m : warnings)
                              w.object([&] { w.field("key", m.key).field("message", m.message); });
                          });
                        });
                        return w.take();
                      },
                      request});
}

}  // namespace swash

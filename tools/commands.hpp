// The subcommands of swash. Each family lives in its own cmd_<family>.cpp and
// adds its subcommands to the root app and the registry; swash.cpp calls
// every register function in the table below. A new family (id, simulate,
// validate, params, ...) is one more file and one more line here.
#pragma once

#include <functional>
#include <string>

#include "cli_common.hpp"
#include "swashplate/analysis/commanded_motion.hpp"
#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"

namespace swash {

// ik, servo, fk (cmd_kinematics.cpp).
void register_kinematics(CLI::App& root, Registry& registry);

// id, simulate (cmd_dynamics.cpp).
void register_dynamics(CLI::App& root, Registry& registry);

// validate (cmd_validate.cpp): against the Simbody reference.
void register_validate(CLI::App& root, Registry& registry);

// compare-mixers, workspace, pitch-curve, servo-loads (cmd_flight.cpp):
// the flight-controller tools of docs/flight.md, with --plot.
void register_flight(CLI::App& root, Registry& registry);

// figures (cmd_figures.cpp): the paper's Figures 7-11, by the Python package.
void register_figures(CLI::App& root, Registry& registry);

// params (cmd_params.cpp): parameter-file template, check, show.
void register_params(CLI::App& root, Registry& registry);

// stack-fit, setup, correction, stack-params (cmd_stack.cpp): flight stacks on this helicopter.
void register_stack(CLI::App& root, Registry& registry);

// draw, animate, export (cmd_draw.cpp): the mechanism drawn, animated, and as an MJCF model.
void register_draw(CLI::App& root, Registry& registry);

// The scenario options simulate and validate share (cmd_dynamics.cpp):
// --scenario NAME (into `name`), --t-end, --dt, --am, bound to `sc`.
class Options;
void add_scenario_options(Options& options, swashplate::Scenario& sc, std::string& name);

// The command history of --commands FILE for simulate and validate
// (cmd_dynamics.cpp): the scenario's rotor speed, phase and moment law fill
// what the file leaves out. Exit 2 naming file:line for a bad file. A
// warning (cli_common.hpp) says what was assumed for a missing rotor-speed
// or moment column, unless the command line gave it (speed_given: the
// rotor speed; moments_given: A_m or nu), and names implausible values.
swashplate::CommandHistory read_commands(const std::string& path, const swashplate::Scenario& sc,
                                         bool speed_given = false, bool moments_given = false);

// Where a run of simulate or validate failed, as the start of its message:
// "at t = 0.053 s (sample 53): " for a scenario, "FILE row 3 (t = 0.02 s): "
// for the command history `history` read from FILE.
std::string failed_sample(const swashplate::Scenario& sc, const swashplate::CommandHistory* history,
                          const std::string& file, long failed);

// Exit 3 for a servo angle outside its servo's travel (cmd_kinematics.cpp;
// fk and draw): such a plate pose exists on paper but the servo cannot put it
// there. `hint` ends the message: what the command's --ignore-travel does.
void check_travel(const swashplate::ServoAngles<double>& phi, const std::string& hint);

// The scenario, or the command history `history` when it is not null (read
// from `file`), run sample by sample (analysis/simulation.hpp) into
// on_sample (cmd_dynamics.cpp; simulate and animate). A failure is the
// Failure that names the sample: its time and index, or the file's row.
void run_motion(const swashplate::Scenario& sc, const swashplate::CommandHistory* history, const std::string& file,
                swashplate::Closure closure,
                const std::function<bool(const swashplate::SampleResult<double>&)>& on_sample);

// tolerance, calibrate (cmd_tolerance.cpp): how exact a measured description is, and calibrating it from readings.
void register_tolerance(CLI::App& root, Registry& registry);

using RegisterFn = void (*)(CLI::App&, Registry&);
inline constexpr RegisterFn command_families[] = {
    register_kinematics,
    register_dynamics,
    register_validate,
    register_flight,
    register_figures,
    register_params,
    register_stack,
    register_draw,
    register_tolerance,
};

}  // namespace swash

// What is wrong with a mechanism description, in words (docs/params.md):
// the model construction's findings (core/model.hpp, build_model) named by
// their key, and plausibility warnings for values that are possible but
// almost certainly a unit mistake.
#pragma once

#include <string>
#include <vector>

#include "swashplate/core/model.hpp"

namespace swashplate {

struct ParamMessage {
  std::string key;      // "servo[2].rod", "plate.inertia[1]", "rotor.blades"
  std::string message;  // "servo 2: the pushrod is too short by 1.3 mm to reach at the design pose"
};

// Every problem build_model finds (empty: the description is a mechanism
// that exists and assembles at its design pose).
std::vector<ParamMessage> validate(const Params& p);

// Values a real helicopter of 250-800 class does not have: a length above
// 1 m, a mass above 10 kg, a centre of mass far outside its body's reach
// ("servo 1: the arm's centre of mass is 0.5 m from its axis on a 15 mm arm").
// Mostly millimetres or grams typed as SI. Warnings, not errors (the CLI's
// --strict makes them errors).
std::vector<ParamMessage> plausibility(const Params& p);

// One finding of build_model in words.
ParamMessage describe_issue(const ParamIssue& issue);

}  // namespace swashplate

// The keys of a parameter file (docs/params.md): one table that names every
// field of Params, its unit and meaning, and the name validate() gives it.
//
// The parameter-file reader, the writer and any tool that sets a single
// parameter by name (e.g. `--set geometry.L=0.03`) share this table, so a
// field added to Params needs one new row here and nowhere else.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "swashplate/core/params.hpp"

namespace swashplate {

// A table of the file: "geometry", "mass.rocker1", ..., "servo3".
struct ParamTable {
  std::string_view name;
  std::string_view meaning;  // one line, for the template's comments
};

// One key of the file. A key holds one number, or (size 3) an array
// [xx, yy, zz] of principal moments of inertia.
struct ParamKey {
  std::string_view table;    // "" for a top-level key (gravity)
  std::string_view name;     // "L"
  int size;                  // 1 or 3
  std::string_view unit;     // SI: "m", "kg", "kg m^2", "rad", "m/s^2"
  std::string_view meaning;  // MODEL.md wording
  // validate()'s ParamIssue::field for this key; for an array, the prefix of
  // the element names (validate() writes "<issue>.xx", "<issue>.yy", ...).
  std::string_view issue;
  double& (*ref)(Params&, int element);

  double get(const Params& p, int element = 0) const { return ref(const_cast<Params&>(p), element); }
  void set(Params& p, int element, double v) const { ref(p, element) = v; }
  // Dotted path in the file: "geometry.L", "gravity".
  std::string path() const;
};

// Every key, in file order (top-level keys first, then table by table).
std::span<const ParamKey> param_keys() noexcept;
// Every table, in file order.
std::span<const ParamTable> param_tables() noexcept;

// The key at a dotted path ("mass.plate.inertia"), or nullptr.
const ParamKey* find_param_key(std::string_view path) noexcept;
// The table at a dotted path ("mass.rocker2"), or nullptr. The implicit
// parent "mass" is not a ParamTable: it only groups the mass tables.
const ParamTable* find_param_table(std::string_view path) noexcept;

// Element names of a size-3 key.
inline constexpr std::string_view kInertiaElements[3] = {"xx", "yy", "zz"};

// Where a validate() issue lives in the file: a key (and, for an array, the
// element), or a whole table (e.g. "servo1": the travel as a whole). Both
// null when the field is unknown to this table (a newer validate()).
struct IssueLocation {
  const ParamKey* key = nullptr;
  int element = -1;  // 0..2 for an array element, -1 for the whole key
  const ParamTable* table = nullptr;
  // The file's name for it: "mass.plate.inertia", "servo1", or the field
  // itself when unknown.
  std::string path;
};
IssueLocation locate_issue(std::string_view issue_field);

}  // namespace swashplate

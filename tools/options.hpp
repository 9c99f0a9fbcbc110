// The options of a swash subcommand, each bound to a field of the library's
// option struct (CompareOptions, WorkspaceOptions, SizingGrid, Scenario, ...)
// or of the command's own state. A field's value when the option is added is
// its default: --help shows it (in degrees for a -deg flag), and an option
// that is not given leaves the field alone, so every default is stated once,
// where the library defines it.
//
// Values are captured as text by CLI11 and parsed strictly by parse()
// (cli_common.hpp: parse_number, parse_list), in the order the options were
// added, so that every malformed value gets the same message format:
//   "--az0: expected a number, got 'x'"
//   "--collective-steps: expected a whole number in [1, 10000], got '0'"
//   "--collective: 6 rad is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch;
//    did you mean degrees? use --collective-deg"
//
// Angles come in twins: --NAME in radians and --NAME-deg in degrees, one of
// them at most (both is a usage error). Each angle has a kind that bounds
// it, so that degrees typed as radians are refused instead of wrapping; the
// bounds are the library's range table (swashplate/io/ranges.def), which the
// file readers and the Python module share:
//   pitch    a blade pitch or a pitch command      |x| <= pi/2
//   tilt     a plate rotation (alpha, beta)        |x| <= pi/2
//   servo    a servo (rocker) angle                |x| <= pi
//   azimuth  a rotor azimuth or a direction        |x| <= 2 pi
// A rotor speed (Options::speed) is bounded the same way: |w| <= 10000 rpm.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "swashplate/core/types.hpp"
#include "swashplate/io/ranges.hpp"

namespace swash {

// The kinds of angle (and speed) of the range table: Angle::pitch, tilt, servo, azimuth.
using Angle = swashplate::Quantity;

// The largest magnitude of an angle of that kind (rad).
double angle_limit(Angle kind);

// [lo, hi], or (lo, hi] when lo_open; the default accepts every finite number.
struct Range {
  double lo = -std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::max();
  bool lo_open = false;
};

class Options {
 public:
  explicit Options(CLI::App& app);
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;
  ~Options();

  // A number in `unit` ("m", "s", "N m"), written into `field`. With
  // `scale`, the number is typed in `unit` and the field holds
  // value * scale (a --*-deg grid range held in radians: scale = 1 deg);
  // the range applies to the typed value.
  Options& number(const std::string& flag, double& field, const std::string& meaning, const std::string& unit,
                  Range range = {}, double scale = 1.0, bool required = false);
  // A speed of kind `kind` (Quantity::rotor_speed) in its SI unit (rad/s),
  // bounded by the range table; a value beyond it that reads as rpm asks
  // "did you mean rpm?" and says what it is in rad/s.
  Options& speed(const std::string& flag, double& field, const std::string& meaning, swashplate::Quantity kind);
  // A whole number in [lo, hi], written as a number ("24", "1e3").
  Options& count(const std::string& flag, int& field, const std::string& meaning, int lo, int hi);
  // The angle twins --NAME (rad) and --NAME-deg (deg).
  Options& angle(const std::string& name, double& field, const std::string& meaning, Angle kind,
                 bool required = false);
  // Angle twins of a comma-separated list: exactly field.size() items (at
  // parse time: a command sizes the field to the mechanism's servo count
  // before parse()), item i of kind kind_of(i, n).
  using AngleKinds = std::function<Angle(std::size_t item, std::size_t count)>;
  Options& angles(const std::string& name, std::vector<double>& field, const std::string& meaning,
                  AngleKinds kind_of, bool required = false);
  // A comma-separated list of exactly field.size() numbers in `unit`. With
  // `kinds`, item i is also a quantity of the range table when
  // kinds(i, n) names one (a rotor rate among servo rates), checked as
  // speed() checks it: "--qd: item 4 of 4: 1500 rad/s is beyond +-10000 rpm
  // ..., the range of a rotor speed; did you mean rpm? ...".
  using ItemKinds = std::function<std::optional<Angle>(std::size_t item, std::size_t count)>;
  Options& list(const std::string& flag, std::vector<double>& field, const std::string& meaning,
                const std::string& unit, bool required = false, ItemKinds kinds = {});
  // One of `choices`; the default is field's value.
  Options& choice(const std::string& flag, std::string& field, std::vector<std::string> choices,
                  const std::string& meaning);
  // exact|paper: the closure of the rotating side (docs/model.md, section 3.3).
  Options& closure(const std::string& flag, swashplate::Closure& field, const std::string& meaning);

  // The CLI11 options behind a flag: --NAME and --NAME-deg for angles.
  std::vector<CLI::Option*> cli(const std::string& flag) const;
  // Whether the flag (or its -deg twin) is on the command line.
  bool given(const std::string& flag) const;
  // Parses every given option into its field; throws the usage Failure.
  void parse();

 private:
  struct Item;
  Item& add(const std::string& flag, const std::string& twin, bool required);
  CLI::App& app_;
  std::vector<std::unique_ptr<Item>> items_;
};

// A number for --help: up to 12 significant digits ("12", "0.001", "15.7079632679").
std::string help_number(double v);

}  // namespace swash

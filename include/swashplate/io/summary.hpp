// A mechanism described for people (`swash params --summary`): each servo's
// azimuth in our sense and in the flight stacks' own, the reference angles
// and the design collective, the pushrods' angles at the design pose, the
// travel left either side, the range of heights a level plate reaches, and
// the template it resembles most. SI units and radians in the struct;
// summary_text() prints degrees and mm, labelled.
#pragma once

#include <string>

#include "swashplate/core/model.hpp"

namespace swashplate {

struct ServoSummary {
  double azimuth = 0;          // ours: the plate ball's, counter-clockwise from the nose seen from above (rad)
  double ardupilot_pos = 0;    // ArduPilot H_SW_H3_SVn_POS: clockwise from the nose, (-180, 180] deg as rad
  double px4_angle = 0;        // PX4 CA_SP0_ANGn: clockwise from the nose, [0, 360) deg as rad
  double phi_ref = 0;          // the working servo angle at the design pose (rad)
  double rod_tilt = 0;         // the pushrod's angle from vertical at the design pose (rad)
  double arm_rod_angle = 0;    // the angle between the arm (hub to ball) and the pushrod there (rad; pi/2 is square)
  double travel_below = 0, travel_above = 0;  // phi_ref - travel_min, travel_max - phi_ref (rad)
  // Rotorflight has no servo angles, only swash types: the servo number
  // (1-based) this servo is under the nearest one (MechanismSummary), 0 if none.
  int rotorflight_servo = 0;
  double rotorflight_azimuth = 0;  // that type's azimuth for it (ours, rad)
};

struct MechanismSummary {
  int servo_count = 0, blades = 0;
  ServoSummary servo[kMaxServos];
  double design_collective = 0;  // blade pitch at the design pose (rad)
  double blade_azimuth = 0;      // blade 1's azimuth at theta_t = 0 (ours, rad)
  bool clockwise = false;
  // The heights h a level plate reaches with every servo within its travel
  // and every rod reaching, from the design pose (m), and what stops it.
  double height_min = 0, height_max = 0;
  int height_min_servo = 0, height_max_servo = 0;  // the servo whose travel or rod ends the range (1-based)
  // The template whose servo azimuths are nearest (same servo count, best
  // matching of the servos), and the RMS of the azimuth differences (rad).
  std::string nearest_template;
  double nearest_rms = 0;
  // 3 servos: the Rotorflight swash type (CP120, CP135, CP140) whose servo
  // azimuths, with the pitch and roll direction flips (negative rates) it
  // needs, lie nearest ours (the largest difference, rad); "" otherwise.
  std::string rotorflight_type;
  bool rotorflight_pitch_flip = false, rotorflight_roll_flip = false;
  double rotorflight_mismatch = 0;
};

// False (and `why`) for an invalid model.
bool summarise(const Params& p, MechanismSummary& out, std::string& why);

// The summary as a table for people: degrees and mm, every azimuth with its sense.
std::string summary_text(const MechanismSummary& s, const std::string& name);

}  // namespace swashplate

// Private to the core: the model construction asks the mixer which branches
// of its closed form give the design pose back from the design command; the
// tests and the bench ask which path a command takes, and the general
// Newton's answer alone (the reference of the fast paths).
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate::detail {

template <class T>
void choose_mixer_branches(Model<T>& m) noexcept;

// The path of an exact-closure command: Table 1's closed form (separable
// mechanisms), the fast path of the general mechanism, or the general
// Newton it falls back to.
enum class MixerPath : unsigned char { closed_form, fast, general };

// plate_pose with the exact closure; fast_path = false runs the general
// Newton (eq. 4.5) and the general first-harmonic Newton only.
template <class T>
Status<T> mixer_pose(const Model<T>& m, const PitchCommand<T>& cmd, PlatePose<T>& out, bool fast_path,
                     MixerPath* path = nullptr) noexcept;
template <class T>
Status<T> mixer_pose(const Model<T>& m, const HarmonicCommand<T>& cmd, PlatePose<T>& out, bool fast_path,
                     MixerPath* path = nullptr) noexcept;

}  // namespace swashplate::detail

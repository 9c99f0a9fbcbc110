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

// The fast paths (mixer_fast.hpp, compiled in mixer_fast.cpp): the
// three-point command's (alpha, beta) at height h for the commanded pitches
// (cos, sin) at both azimuths, and the first-harmonic command's pose from
// the three-point start in x/t. False where they leave their domain.
template <class T>
bool fast_three_point(const Model<T>& m, T h, const T (&cth)[2], const T (&sth)[2], PoseTrig<T>& out,
                      bool coarse) noexcept;
template <class T>
bool fast_harmonic(const Model<T>& m, const Vec3<T>& target, T cb, T sb, PlatePose<T>& x, PoseTrig<T>& t) noexcept;

// plate_pose with the exact closure; fast_path = false runs the general
// Newton (eq. 4.5) and the general first-harmonic Newton only.
template <class T>
Status<T> mixer_pose(const Model<T>& m, const PitchCommand<T>& cmd, PlatePose<T>& out, bool fast_path,
                     MixerPath* path = nullptr) noexcept;
template <class T>
Status<T> mixer_pose(const Model<T>& m, const HarmonicCommand<T>& cmd, PlatePose<T>& out, bool fast_path,
                     MixerPath* path = nullptr) noexcept;

}  // namespace swashplate::detail

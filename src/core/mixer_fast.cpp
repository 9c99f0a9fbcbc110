// The mixer's fast paths (mixer_fast.hpp), compiled apart from mixer.cpp so
// that their size leaves the inlining of Table 1's closed form as it was.
#include "mixer_fast.hpp"

#include "mixer_detail.hpp"

namespace swashplate::detail {

template <class T>
bool fast_three_point(const Model<T>& m, T h, const T (&cth)[2], const T (&sth)[2], PoseTrig<T>& out,
                      bool coarse) noexcept {
  return fastmix::three_point(m, h, cth, sth, out, coarse);
}

template <class T>
bool fast_harmonic(const Model<T>& m, const Vec3<T>& target, T cb, T sb, PlatePose<T>& x, PoseTrig<T>& t) noexcept {
  return fastmix::harmonic(m, target, cb, sb, x, t);
}

#define SWASHPLATE_INSTANTIATE(T)                                                                             \
  template bool fast_three_point(const Model<T>&, T, const T (&)[2], const T (&)[2], PoseTrig<T>&, bool) noexcept; \
  template bool fast_harmonic(const Model<T>&, const Vec3<T>&, T, T, PlatePose<T>&, PoseTrig<T>&) noexcept;

SWASHPLATE_INSTANTIATE(double)
SWASHPLATE_INSTANTIATE(float)

}  // namespace swashplate::detail

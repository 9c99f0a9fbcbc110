// Private to the core: the model construction asks the mixer which branches
// of its closed form give the design pose back from the design command.
#pragma once

#include "swashplate/core/model.hpp"

namespace swashplate::detail {

template <class T>
void choose_mixer_branches(Model<T>& m) noexcept;

}  // namespace swashplate::detail

// core/linear_mixer.hpp in Python: the design command (the linear law
// itself, its limits and comparison are bound with the flight tools,
// bind_flight.cpp).
#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/linear_mixer.hpp"

namespace swashplate::python {

void expose_linear_mixer(py::module_& m) {
  using py::arg;
  m.def(
      "design_command",
      [](const ModelLike& model) {
        const ModelArg model_arg(model);
        const PitchCommand<double> c = design_command(model_arg.get());
        Array a(Shape{3});
        a.mutable_data()[0] = c.collective, a.mutable_data()[1] = c.az0, a.mutable_data()[2] = c.az90;
        return a;
      },
      py::kw_only(), arg("model") = py::none(),
      "The design command (3,): blade 1's pitch at the design pose as (collective, az0, az90) (a\n"
      "level plate gives the same pitch at every azimuth); mix() of it is phi_ref.");
}

}  // namespace swashplate::python

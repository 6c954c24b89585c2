// Fuzz target: a case-file expression (muParser), compiled as the readers compile one, in x and y (initial
// velocity) and in t (a prescribed motion), and evaluated at a few points. Refusing it with an InputError is
// the expression's job; any other exception, a crash, a leak or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "isph/core/errors.hpp"
#include "isph/core/expression.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  constexpr double points[] = {0.0, 1.0, -2.5, 1e-300, 1e300};
  try {
    const isph::Expression field(text, "initial.velocity[0]");
    for (double x : points)
      for (double y : points) field({x, y});
  } catch (const isph::InputError&) {
  }
  try {
    const isph::Expression motion(text, "bodies.0.angular_velocity", {"t"});
    for (double t : points) motion({t});
  } catch (const isph::InputError&) {
  }
  return 0;
}

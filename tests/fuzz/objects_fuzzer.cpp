// Fuzz target: an object catalogue file (`graspctl trial --objects F.toml`): parsing and checking
// the TOML, then what the grasp planner is told of each object it accepted (its expected object)
// and the look-up by id. Grasp planning itself is left out: its search takes seconds per object
// in this build (the campaign target plans the shipped catalogue's grasps). Bad input may only
// ever be a graspctl::Error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "controller/errors.hpp"
#include "sim/object_catalogue.hpp"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspctl;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::from_toml(text, "fuzz.toml");
    for (const sim::ObjectModel& object : catalogue.objects()) {
      require(&catalogue.get(object.id) == &object || catalogue.get(object.id).id == object.id);
      require(std::isfinite(object.grasp_height) && std::isfinite(object.grasp_width) &&
              object.mass > 0.0 && !object.parts.empty());
      (void)sim::expected_object(object);
    }
  } catch (const Error&) {
    // refused with a message: what bad input must get
  }
  return 0;
}

// The registry of swelling drivers: name, summary and factory of each, in enum order.
#include "swelldem/dem/drivers.hpp"

#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem::dem {

const std::vector<DriverInfo>& drivers() {
  static const std::vector<DriverInfo> list = {
      {Driver::rate, "rate", "x from eq. 3 in the step count over `steps` swelling steps (the paper's procedure)",
       &make_rate_driver},
      {Driver::quasi_static, "quasi_static",
       "x in increments, each relaxed until the unbalanced-force ratio and the plate's relative travel "
       "are below qs_tolerance", &make_quasi_static_driver},
  };
  return list;
}

std::vector<std::string> driver_names() {
  std::vector<std::string> names;
  for (const auto& d : drivers()) names.emplace_back(d.name);
  return names;
}

Driver driver_from_name(std::string_view name) {
  for (const auto& d : drivers())
    if (d.name == name) return d.driver;
  throw InputError(fmt::format("unknown driver '{}': known drivers are {}", name, fmt::join(driver_names(), ", ")));
}

std::string_view to_string(Driver driver) { return drivers().at(static_cast<std::size_t>(driver)).name; }

std::unique_ptr<SwellingDriver> make_driver(Driver driver) { return drivers().at(static_cast<std::size_t>(driver)).make(); }

}  // namespace swelldem::dem

// The scene names a user can choose from, listed from the registries for --help.
#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/dem/contact_laws.hpp"
#include "swelldem/dem/drivers.hpp"

namespace swelldem::cli {

std::string registry_help() {
  std::string s = "Contact laws (scene key contact_law):\n";
  for (const auto& l : dem::contact_laws()) s += fmt::format("  {:<14} {}\n", l.name, l.summary);
  s += "Swelling drivers (scene key driver):\n";
  for (const auto& d : dem::drivers()) s += fmt::format("  {:<14} {}\n", d.name, d.summary);
  return s;
}

}  // namespace swelldem::cli

// apps/shipped_data.hpp — where the program finds the data it ships (the defaults of its commands).
//
// The library takes every path as an argument; only the program knows where its own data lie. An
// installed swelldem (cmake --install, the Debian package) keeps them beside itself, in
// <prefix>/share/swelldem/data for <prefix>/bin/swelldem, and finds them from its own path, so a
// moved prefix still works. A program run from its build folder uses the source tree's data/
// (SWELLDEM_DATA_DIR, named when it was built).
#pragma once

#include <string>
#include <string_view>

namespace swelldem::cli {

// The folder of the shipped data.
std::string shipped_data_dir();
// The shipped file `relative` (e.g. "scenes/oedometer.toml"); "" gives the folder itself.
std::string shipped_data(std::string_view relative);

}  // namespace swelldem::cli

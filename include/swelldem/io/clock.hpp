// io/clock.hpp — when a run started, as its results state it.
//
// Results name the date of their run ("2026-12-20 15:03:43 UTC"), always in UTC so that two
// machines in different zones write the same kind of stamp. It is a run fact: outputs compared
// between runs leave it out.
#pragma once

#include <string>

namespace swelldem::io {

// The current time, "YYYY-MM-DD HH:MM:SS UTC".
std::string utc_now();

}  // namespace swelldem::io

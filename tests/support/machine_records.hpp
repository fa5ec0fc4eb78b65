// tests/support/machine_records.hpp — synthetic compression tests recorded as a testing machine records them.
#pragma once

#include "swelldem/fit/synthetic.hpp"

namespace swelldem::test {

// `o` with the piston starting 5-20 um above the particle, a tare of up to 2 mN and 1 mN of
// load-cell noise (negative readings kept), read every 0.5 um.
inline fit::SyntheticOptions as_machine_records(fit::SyntheticOptions o) {
  o.seating_min = 5e-6;
  o.seating_max = 20e-6;
  o.tare_max = 2e-3;
  o.noise = 1e-3;
  o.displacement_step = 0.5e-6;
  return o;
}

}  // namespace swelldem::test

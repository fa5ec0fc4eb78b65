// fit/test_curve.hpp — from a test's readings as the machine wrote them to the
// points its stiffness is measured on.
//
// The one place where a raw force–displacement record becomes eq. 2's input:
// the branches (fit/cycles.hpp), the contact, tare and noise of the first
// loading branch (fit/contact.hpp), the readings refused (a force below the
// tare by more than 10 noise sd, or, without readings
// before contact, any negative force; a curve that never leaves the noise),
// the brittle break, and then the first loading branch re-zeroed at contact,
// net of the tare and ended at the break: the points the window counts from.
// The readings as read stay in the test (raw_*) for the figures.
#pragma once

#include "swelldem/error.hpp"
#include "swelldem/fit/compression.hpp"

namespace swelldem::fit {

// Prepares one test in place (see above). `force_column` names the file and
// column of the forces for a refusal (its line is set per reading).
void prepare_test_curve(CompressionTest& test, const CompressionOptions& options, const Location& force_column);
// The cycles of a prepared test whose displacement turns back (its diameter known).
void measure_cycles(CompressionTest& test, const CompressionOptions& options);

}  // namespace swelldem::fit

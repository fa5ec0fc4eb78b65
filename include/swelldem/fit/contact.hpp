// fit/contact.hpp — where a compression test's particle is first touched, from
// the readings themselves, and where it breaks.
//
// A testing machine starts the piston a little above the particle: the first
// readings are travel in air, where the load cell reads its tare offset plus
// noise. So the contact point is found from the data, not assumed at the
// file's zero: the tare and the noise level are the median and the robust
// (MAD) scatter of the leading readings that stay in the noise; the onset is
// the first of three readings in a row more than `threshold` noise sd above
// the tare; the contact is where the initial linear loading branch (onset to
// onset + window) extended back meets zero net force (toe compensation, as
// testing-machine software does). A file without such leading readings
// (fewer than min_baseline) starts at contact: its zero is kept and nothing
// is subtracted, so a file already cleaned by hand is read as before.
// A brittle break is a drop of the force below 90 % of the largest force
// reached so far, by more than 10 noise sd: the test is flagged brittle, and
// with end_at_break the loading branch used for the stiffness ends at the
// reading before the drop (by default the window runs on, as the shipped
// results were made). docs/fit.md has the rules and their failure modes.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace swelldem::fit {

enum class ContactRule { toe, onset, off };
std::string to_string(ContactRule r);
ContactRule parse_contact_rule(const std::string& s);  // "toe" | "onset" | "off"

struct ContactOptions {
  ContactRule rule = ContactRule::toe;  // off: the file's zero is the contact, forces as read
  double threshold = 5.0;               // onset: net force above this many noise sd
  std::size_t min_baseline = 5;         // leading readings in the noise needed to estimate tare and noise
  bool end_at_break = false;            // true: the stiffness window ends at a brittle break
};

struct Contact {
  bool found = false;        // false: the file's zero is the contact (no readings before contact, or rule off)
  std::size_t baseline = 0;  // readings before the onset used for tare and noise
  std::size_t onset = 0;     // index of the first reading out of the noise
  double tare = 0.0;         // N, subtracted from every force
  double noise = std::numeric_limits<double>::quiet_NaN();  // N, sd of the readings before contact (NaN: none)
  double displacement = 0.0; // m, reading at contact: displacements are re-zeroed there
  bool toe_flag = false;     // the extended line met zero force outside [first reading, onset]: onset used
};

struct Break {
  bool found = false;
  std::size_t last = 0;      // index of the last reading before the drop (kept)
  double displacement = 0.0; // m from contact, of that reading
  double force = 0.0;        // N (net), the force reached
  double after = 0.0;        // N (net), the force after the drop
  bool ends_window = false;  // the stiffness points end before the drop (ContactOptions::end_at_break)
};

// Contact of the loading branch given by the first n readings (raw SI values
// in file order). Throws nothing: a curve that never leaves the noise has
// onset == n (the caller refuses it, naming the file).
Contact find_contact(const std::vector<double>& d, const std::vector<double>& f, std::size_t n, double window,
                     const ContactOptions& options);

// The first brittle break of the loading branch [c.onset, n) inside the
// window (the reading after the drop at most `window` from contact), or none.
Break find_break(const std::vector<double>& d, const std::vector<double>& f, std::size_t n, double window,
                 const Contact& c);

// Robust noise sd of a series from its successive differences (trend-free):
// 1.4826 · MAD(Δf) / √2. For curves without readings before contact.
double difference_noise(const std::vector<double>& f, std::size_t begin, std::size_t end);

}  // namespace swelldem::fit

#include "swelldem/dem/contact_linear.hpp"

namespace swelldem::dem {

double LinearSpring::energy(double kc, double /*rstar*/, double delta) { return 0.5 * kc * delta * delta; }

double LinearSpring::overlap(double kc, double /*rstar*/, double force) { return force / kc; }

}  // namespace swelldem::dem

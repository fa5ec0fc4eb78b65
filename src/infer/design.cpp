// The Halton design (infer/design.hpp).
#include "swelldem/infer/design.hpp"

#include <array>

#include "swelldem/error.hpp"

namespace swelldem::infer {

double radical_inverse(long i, int base) {
  double inv = 1.0 / base, f = inv, r = 0.0;
  for (long k = i; k > 0; k /= base) {
    r += f * static_cast<double>(k % base);
    f *= inv;
  }
  return r;
}

Eigen::MatrixXd halton_design(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int n, long skip) {
  static constexpr std::array<int, 8> primes = {2, 3, 5, 7, 11, 13, 17, 19};
  if (lo.size() > static_cast<Eigen::Index>(primes.size())) throw InputError("a Halton design of at most 8 parameters");
  Eigen::MatrixXd z(n, lo.size());
  for (int i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < lo.size(); ++j)
      z(i, j) = lo[j] + (hi[j] - lo[j]) * radical_inverse(skip + i + 1, primes[static_cast<std::size_t>(j)]);
  return z;
}

}  // namespace swelldem::infer

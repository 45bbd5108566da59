#pragma once
// Powers with small integer exponents by multiplication (several times faster than std::pow,
// equal to it up to round-off).
#include <cmath>

namespace gransph {

/// f^n for n in 0..15 by a fixed square-and-multiply. A select, not a branch, picks each factor
/// (times 1.0 is exact), so that a loop calling it over arrays vectorises (the SPH pair loops).
inline double pow_n(double f, int n) {
  double out = 1.0;
  for (int bit = 0; bit < 4; ++bit) {
    out *= ((n >> bit) & 1) ? f : 1.0;
    f *= f;
  }
  return out;
}

/// x^e: by pow_n when e is an integer in 0..15 (the exponents of Table 3 are), else std::pow.
inline double power(double x, double e) {
  const int n = static_cast<int>(e);
  return (e == n && n >= 0 && n < 16) ? pow_n(x, n) : std::pow(x, e);
}

}  // namespace gransph

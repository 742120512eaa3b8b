// Deterministic randomness: the same seed gives the same numbers on every run and thread count.
#pragma once

#include <cstdint>

namespace itmnav::sim {

/// splitmix64 finaliser: a well-mixed 64-bit hash of `x`.
std::uint64_t mix64(std::uint64_t x);
/// Hash of several integers, for per-item random streams (seed, row, col, ...).
std::uint64_t hashCombine(std::uint64_t a, std::uint64_t b);

/// xoshiro256** generator with its own distributions (std:: distributions are not portable).
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  double uniform();                          ///< [0, 1)
  double uniform(double lo, double hi);      ///< [lo, hi)
  double normal();                           ///< standard normal (Box-Muller)
  int uniformInt(int lo, int hi);            ///< [lo, hi]

 private:
  std::uint64_t s_[4];
};

/// Standard normal value determined by `key` alone.
double hashedNormal(std::uint64_t key);
/// Uniform [0, 1) value determined by `key` alone.
double hashedUniform(std::uint64_t key);

/// Smooth 2D value noise in [-1, 1] with unit feature size, determined by `seed`.
double valueNoise(double x, double y, std::uint64_t seed);
/// Fractal sum of `octaves` value-noise layers; first wavelength `wavelength` metres,
/// each next one half as long and `gain` times as strong. Result roughly in [-1, 1].
double fractalNoise(double x, double y, double wavelength, int octaves, double gain, std::uint64_t seed);

}  // namespace itmnav::sim

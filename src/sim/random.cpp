#include "itmnav/sim/random.h"

#include <cmath>

namespace itmnav::sim {

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t hashCombine(std::uint64_t a, std::uint64_t b) { return mix64(a ^ (mix64(b) + 0x632BE59BD9B4E019ULL)); }

namespace {
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
double toUnit(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }
}  // namespace

Rng::Rng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) {
    x = mix64(x);
    s = x;
  }
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return toUnit(next()); }
double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
int Rng::uniformInt(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }

double Rng::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double hashedUniform(std::uint64_t key) { return toUnit(mix64(key)); }

double hashedNormal(std::uint64_t key) {
  const double u1 = 1.0 - toUnit(mix64(key));
  const double u2 = toUnit(mix64(key ^ 0xD1B54A32D192ED03ULL));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

namespace {
double lattice(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  return 2.0 * hashedUniform(hashCombine(hashCombine(seed, static_cast<std::uint64_t>(i)), static_cast<std::uint64_t>(j))) - 1.0;
}
double smooth(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
}  // namespace

double valueNoise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  const double tx = smooth(x - fx), ty = smooth(y - fy);
  const double a = lattice(i, j, seed), b = lattice(i + 1, j, seed);
  const double c = lattice(i, j + 1, seed), d = lattice(i + 1, j + 1, seed);
  return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty;
}

double fractalNoise(double x, double y, double wavelength, int octaves, double gain, std::uint64_t seed) {
  double sum = 0, amplitude = 1, norm = 0, w = wavelength;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * valueNoise(x / w, y / w, hashCombine(seed, static_cast<std::uint64_t>(o)));
    norm += amplitude;
    amplitude *= gain;
    w *= 0.5;
  }
  return sum / norm;
}

}  // namespace itmnav::sim

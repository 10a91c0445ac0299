#pragma once
// Counter-based random numbers and procedural noise for the simulator. Every value is a pure
// function of its integer inputs (seed, stream, coordinates), so a frame renders bit-identically
// whatever the thread count or the order in which rows are processed: there is no shared RNG.
//
// Threading: all functions are pure and thread-safe.

#include <cmath>
#include <cstdint>

namespace aotrack::sim {

// A 64-bit mixer (the splitmix64 finaliser): good avalanche for sequential counters.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Hash of up to four integer keys.
constexpr std::uint64_t hash_keys(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0,
                                  std::uint64_t d = 0) {
  std::uint64_t h = mix64(a);
  h = mix64(h ^ (b + 0x632BE59BD9B4E019ULL));
  h = mix64(h ^ (c + 0x85157AF5ULL));
  h = mix64(h ^ (d + 0x2545F4914F6CDD1DULL));
  return h;
}

// Uniform in [0, 1) from the top 53 bits.
constexpr double uniform01(std::uint64_t h) {
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Uniform in [-1, 1).
constexpr double uniform_pm1(std::uint64_t h) { return 2.0 * uniform01(h) - 1.0; }

// Approximately standard normal from one hash: the sum of four 16-bit uniforms, rescaled to unit
// variance (Irwin-Hall, n = 4; tails are cut at +-3.46 sigma). Cheap enough per pixel.
inline float gauss_from_hash(std::uint64_t h) {
  const float s = static_cast<float>(h & 0xFFFF) + static_cast<float>((h >> 16) & 0xFFFF) +
                  static_cast<float>((h >> 32) & 0xFFFF) + static_cast<float>((h >> 48) & 0xFFFF);
  // Mean 4 * 32767.5, variance 4 * (65536^2 - 1) / 12.
  constexpr float kMean = 131070.0f;
  constexpr float kInvSigma = 1.0f / 37837.23f;
  return (s - kMean) * kInvSigma;
}

// Standard normal (Box-Muller) for the few places that need full tails (sensor errors).
inline double gauss_box_muller(std::uint64_t h) {
  const double u1 = (static_cast<double>(h >> 40) + 0.5) * (1.0 / 16777216.0);  // (0, 1)
  const double u2 = static_cast<double>(h & 0xFFFFFF) * (1.0 / 16777216.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// Value noise on the integer lattice, smoothly interpolated (quintic fade), in [-1, 1].
// x, y in lattice units. seed selects an independent field.
inline float value_noise2(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const float tx = static_cast<float>(x - fx);
  const float ty = static_cast<float>(y - fy);
  // One multiply-xorshift round per lattice point: plenty for texture, 4x cheaper than
  // hash_keys.
  auto lattice = [seed](std::int64_t i, std::int64_t j) {
    std::uint64_t h = seed ^ (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL) ^
                      (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL);
    h ^= h >> 32;
    h *= 0xD6E8FEB86659FD93ULL;
    h ^= h >> 32;
    return static_cast<float>(static_cast<std::int32_t>(h & 0xFFFFFFFFu)) * (1.0f / 2147483648.0f);
  };
  const float v00 = lattice(ix, iy);
  const float v10 = lattice(ix + 1, iy);
  const float v01 = lattice(ix, iy + 1);
  const float v11 = lattice(ix + 1, iy + 1);
  const float sx = tx * tx * tx * (tx * (tx * 6.0f - 15.0f) + 10.0f);
  const float sy = ty * ty * ty * (ty * (ty * 6.0f - 15.0f) + 10.0f);
  const float a = v00 + (v10 - v00) * sx;
  const float b = v01 + (v11 - v01) * sx;
  return a + (b - a) * sy;
}

// 1-D value noise in [-1, 1] (for smooth time series: turbulence, exposure drift).
inline double value_noise1(std::uint64_t seed, double t) {
  const double ft = std::floor(t);
  const auto it = static_cast<std::int64_t>(ft);
  const double u = t - ft;
  const double s = u * u * u * (u * (u * 6.0 - 15.0) + 10.0);
  const double a = uniform_pm1(hash_keys(seed, static_cast<std::uint64_t>(it)));
  const double b = uniform_pm1(hash_keys(seed, static_cast<std::uint64_t>(it + 1)));
  return a + (b - a) * s;
}

// Fractal sum of value noise: octaves at doubling frequency and halving amplitude, starting at
// lattice scale 1. Only octaves whose wavelength (in lattice units of the first octave) is longer
// than min_wavelength are summed, with the last one faded in, so distant (minified) texture is
// band-limited instead of aliased. Result roughly in [-1, 1].
inline float fbm2(std::uint64_t seed, double x, double y, int octaves,
                  double min_wavelength = 0.0) {
  float sum = 0.0f;
  float amp = 0.5f;
  float norm = 0.0f;
  double freq = 1.0;
  for (int o = 0; o < octaves; ++o) {
    const double wavelength = 1.0 / freq;
    if (wavelength <= min_wavelength) break;
    // Fade the octave in over one octave above the cut-off.
    float w = 1.0f;
    if (wavelength < 2.0 * min_wavelength) {
      w = static_cast<float>(wavelength / min_wavelength - 1.0);
    }
    sum += w * amp *
           value_noise2(seed + static_cast<std::uint64_t>(o) * 7919u, x * freq + 0.37 * o,
                        y * freq - 0.61 * o);
    norm += amp;
    amp *= 0.5f;
    freq *= 2.0;
  }
  return norm > 0.0f ? sum / norm : 0.0f;
}

}  // namespace aotrack::sim

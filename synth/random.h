// Portable random variates from std::mt19937_64, whose output sequence the C++ standard fixes.
// The library's std::*_distribution classes are implementation-defined, so the generator
// forms its variates itself: the same seed gives the same bytes with any standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "core/units.h"

namespace trackride::synth {

// Uniform on [0, 1): the top 53 bits of one 64-bit word, times 2^-53.
inline double UniformHalfOpen(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

// Uniform on (0, 1]: 1 - UniformHalfOpen, never 0, so its logarithm is finite.
inline double UniformOpenClosed(std::mt19937_64& engine) { return 1.0 - UniformHalfOpen(engine); }

// Exp(1) by inversion: -ln U, U on (0, 1].
inline double StandardExponential(std::mt19937_64& engine) {
  return -std::log(UniformOpenClosed(engine));
}

// N(0, 1) by Box-Muller from two uniforms (one normal per pair, no cached state).
inline double StandardNormal(std::mt19937_64& engine) {
  const double r = std::sqrt(-2.0 * std::log(UniformOpenClosed(engine)));
  return r * std::cos(2.0 * kPi * UniformHalfOpen(engine));
}

// Integer uniform on [0, n) by rejection-free multiply-shift (bias below 2^-53 for n < 2^11).
inline std::uint64_t UniformIndex(std::mt19937_64& engine, std::uint64_t n) {
  return static_cast<std::uint64_t>(UniformHalfOpen(engine) * static_cast<double>(n)) % n;
}

// SplitMix64 finaliser (Steele, Lea, Flood 2014): derives independent-looking seeds for each
// channel from the survey seed. Kept to 53 bits, so a JSON reader that holds numbers as
// doubles reads the seeds in truth.json exactly.
inline std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return (z ^ (z >> 31)) >> 11;
}

}  // namespace trackride::synth

// Internal: the seed of one of the run's random streams (rough-ground heights, motion
// variation), made from the run's seed so that each stream is its own and the sensor noise,
// which draws from the seed itself, keeps its draws.
#pragma once

#include <cstdint>

namespace legwheel::sim {

/// SplitMix64 of seed + golden-ratio increment x stream (stream: a constant per use).
inline uint64_t StreamSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * stream;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace legwheel::sim

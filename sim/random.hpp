#pragma once
// Portable random numbers: std::mt19937_64 is specified bit for bit by the standard, but the
// standard distributions are not, so the few we need are written out here.
#include <cstdint>
#include <random>

namespace flowarrest::sim {

// Uniform double in [0, 1) from the top 53 bits.
inline double uniform01(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

} // namespace flowarrest::sim

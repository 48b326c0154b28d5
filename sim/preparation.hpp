#pragma once
// preparation: initial states. Random sequential addition of non-overlapping spheres.
#include "sim/cell.hpp"
#include "sim/particles.hpp"

#include <cstdint>

namespace flowarrest::sim {

// Edge of the cube in which the particles fill the packing fraction phi.
double cube_edge_for_packing_fraction(const Particles& p, double phi);

// Places every particle at a uniformly random scaled position, rejecting overlaps, in the
// order of their index (so one seed gives one configuration). Velocities are set to zero.
// Throws ConfigError when a particle cannot be placed in max_attempts_per_particle tries,
// which happens only at packing fractions far above the dilute starts this is meant for.
void random_insertion(Particles& p, const Cell& cell, std::uint64_t seed,
                      long max_attempts_per_particle = 100000);

} // namespace flowarrest::sim

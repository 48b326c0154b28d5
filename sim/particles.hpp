#pragma once
// particles: the state of N spheres as a structure of arrays. Positions are kept in scaled
// (fractional) coordinates s, so that the cell can deform under them; x = h s is a cache
// refreshed by the integrator. Velocities u are peculiar: relative to the affine flow L r.
#include "sim/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace flowarrest::sim {

struct Particles {
    std::vector<Vec3> s;      // scaled position (not wrapped between neighbor rebuilds)
    std::vector<Vec3> x;      // real position h s (cache)
    std::vector<Vec3> u;      // peculiar velocity, d/tau0
    std::vector<Vec3> omega;  // angular velocity, 1/tau0
    std::vector<Vec3> force;  // total force, k_n d
    std::vector<Vec3> torque; // total torque, k_n d^2
    std::vector<double> radius, mass, inv_mass, inv_inertia;

    std::size_t size() const { return radius.size(); }
    void resize(std::size_t n);
    // Reorders every array: new particle k is old particle new_to_old[k].
    void permute(const std::vector<std::int32_t>& new_to_old);
};

struct PolydispersityParams {
    long n = 1000;              // number of spheres, > 0
    double width = 0.1;         // diameters uniform in [(1 - width) d, (1 + width) d], in [0, 1)
    double mean_diameter = 1.0; // d, the length unit
    std::vector<std::string> validate() const;
};

// Mean of D^3 for D uniform in [(1-w), (1+w)] (in units of d^3): ((1+w)^4 - (1-w)^4) / (8 w).
double mean_cubed_diameter(double width);

// Spheres with seeded uniform diameters, masses proportional to D^3 so that the mean mass of
// the distribution is 1 (density rho = 6 / (pi <D^3>)), and solid-sphere inertia m D^2 / 10.
// Positions and velocities are zero. The same seed gives the same diameters on any platform.
Particles make_polydisperse(const PolydispersityParams& params, std::uint64_t seed);

// Total solid volume sum pi D^3 / 6.
double solid_volume(const Particles& p);

} // namespace flowarrest::sim

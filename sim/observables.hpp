#pragma once
// observables: pure functions of the state (stress tensor, packing fraction, coordination,
// energies, strain rate). They never write. Stresses are compressive-positive (docs/method.md section 4.2).
#include "sim/cell.hpp"
#include "sim/particles.hpp"

namespace flowarrest::sim {

// Sum over particles of m u (x) u, with u the velocity relative to the affine flow.
Mat3 kinetic_stress_sum(const Particles& p);
// The Cauchy stress from the two sums: (K + W)/V symmetrised (cauchy_stress with K given).
Mat3 cauchy_stress_from_sums(const Mat3& kinetic_sum, const Mat3& contact_virial,
                             const Cell& cell);

// Cauchy stress (1/V) [sum m u (x) u + sum_contacts r_ij (x) F_ij], symmetrised
// (frictional contacts make the contact sum slightly asymmetric).
Mat3 cauchy_stress(const Particles& p, const Cell& cell, const Mat3& contact_virial);

struct StressInvariants {
    double p;   // pressure, tr(sigma) / 3
    double tau; // deviatoric invariant sqrt(tau':tau' / 2)
    double mu;  // tau / p; 0 when p <= 0 (no load, so no defined ratio)
};
StressInvariants stress_invariants(const Mat3& sigma);

// Strain-rate tensor D = (L + L^T)/2.
Mat3 strain_rate_tensor(const Mat3& L);
// gamma_dot = sqrt(2 D':D'), D' the deviator of D: equals the shear rate in simple shear.
double shear_rate_invariant(const Mat3& L);
// sqrt(2 D:D), the volume rate included (sqrt(6) |e| for L = e I).
double full_strain_rate(const Mat3& L);
// Volumetric strain rate tr D (negative in compression).
double volumetric_rate(const Mat3& L);

// Solid volume over cell volume.
double packing_fraction(const Particles& p, const Cell& cell);
// Mean contacts per particle, Z = 2 N_c / N.
double coordination_number(long contacts, std::size_t n);
// (1/2) sum m |u|^2 and (1/2) sum I |omega|^2.
double translational_kinetic_energy(const Particles& p);
double rotational_kinetic_energy(const Particles& p);

// Total momentum sum m (u + L x) and angular momentum about the origin
// sum [x x m (u + L x) + I omega], from real positions x.
Vec3 total_momentum(const Particles& p, const Cell& cell);
Vec3 total_angular_momentum(const Particles& p, const Cell& cell);

} // namespace flowarrest::sim

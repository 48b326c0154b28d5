#include "sim/observables.hpp"

#include <cmath>

namespace flowarrest::sim {

Mat3 kinetic_stress_sum(const Particles& p) {
    Mat3 sum = Mat3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i)
        sum.noalias() += p.mass[i] * p.u[i] * p.u[i].transpose();
    return sum;
}

Mat3 cauchy_stress_from_sums(const Mat3& kinetic_sum, const Mat3& contact_virial,
                             const Cell& cell) {
    const Mat3 total = kinetic_sum + contact_virial;
    return 0.5 * (total + total.transpose()) / cell.volume();
}

Mat3 cauchy_stress(const Particles& p, const Cell& cell, const Mat3& contact_virial) {
    return cauchy_stress_from_sums(kinetic_stress_sum(p), contact_virial, cell);
}

StressInvariants stress_invariants(const Mat3& sigma) {
    const double pressure = sigma.trace() / 3.0;
    const Mat3 dev = sigma - pressure * Mat3::Identity();
    const double tau = std::sqrt(0.5 * dev.cwiseProduct(dev).sum());
    return {pressure, tau, pressure > 0.0 ? tau / pressure : 0.0};
}

Mat3 strain_rate_tensor(const Mat3& L) { return 0.5 * (L + L.transpose()); }

double shear_rate_invariant(const Mat3& L) {
    const Mat3 D = strain_rate_tensor(L);
    const Mat3 dev = D - (D.trace() / 3.0) * Mat3::Identity();
    return std::sqrt(2.0 * dev.cwiseProduct(dev).sum());
}

double full_strain_rate(const Mat3& L) {
    const Mat3 D = strain_rate_tensor(L);
    return std::sqrt(2.0 * D.cwiseProduct(D).sum());
}

double volumetric_rate(const Mat3& L) { return L.trace(); }

double packing_fraction(const Particles& p, const Cell& cell) {
    return solid_volume(p) / cell.volume();
}

double coordination_number(long contacts, std::size_t n) {
    return n ? 2.0 * static_cast<double>(contacts) / static_cast<double>(n) : 0.0;
}

double translational_kinetic_energy(const Particles& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        e += 0.5 * p.mass[i] * p.u[i].squaredNorm();
    return e;
}

double rotational_kinetic_energy(const Particles& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        e += 0.5 * p.omega[i].squaredNorm() / p.inv_inertia[i];
    return e;
}

Vec3 total_momentum(const Particles& p, const Cell& cell) {
    Vec3 sum = Vec3::Zero();
    const Mat3& L = cell.velocity_gradient();
    for (std::size_t i = 0; i < p.size(); ++i)
        sum += p.mass[i] * (p.u[i] + L * p.x[i]);
    return sum;
}

Vec3 total_angular_momentum(const Particles& p, const Cell& cell) {
    Vec3 sum = Vec3::Zero();
    const Mat3& L = cell.velocity_gradient();
    for (std::size_t i = 0; i < p.size(); ++i)
        sum += p.mass[i] * p.x[i].cross(p.u[i] + L * p.x[i]) + p.omega[i] / p.inv_inertia[i];
    return sum;
}

} // namespace flowarrest::sim

#include "sim/integrator.hpp"

#include "common/errors.hpp"

#include "sim/parallel.hpp"

#include <cstdint>
#include <string>

namespace flowarrest::sim {

void kick_particles(Particles& p, const Mat3& L, double dt, bool rotate) {
    const auto n = static_cast<std::int64_t>(p.size());
    const double half_dt = 0.5 * dt;
    const bool affine = !L.isZero(0.0);
    const Mat3 E = exp_upper_triangular(-L, 0.25 * dt);
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
    for (std::int64_t ii = 0; ii < n; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        if (affine) {
            p.u[i] = E * (E * p.u[i] + (half_dt * p.inv_mass[i]) * p.force[i]);
        } else {
            p.u[i] += (half_dt * p.inv_mass[i]) * p.force[i];
        }
        if (rotate)
            p.omega[i] += (half_dt * p.inv_inertia[i]) * p.torque[i];
    }
}

void drift(Particles& p, Cell& cell, double dt, long step) {
    const Mat3& L = cell.velocity_gradient();
    Mat3 h_mid_inv = cell.h_inv();
    if (!L.isZero(0.0)) {
        const Mat3 h_mid = exp_upper_triangular(L, 0.5 * dt) * cell.h();
        h_mid_inv = h_mid.inverse();
        const Mat3 h_new = exp_upper_triangular(L, dt) * cell.h();
        if (!Cell::validate(h_new).empty())
            throw NumericalError("step " + std::to_string(step) +
                                 ": cell matrix h became non-finite or inverted (blown-up run)");
        cell.set_h(h_new);
    }
    const Mat3 h = cell.h();
    const Mat3 step_map = dt * h_mid_inv;
    const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
    for (std::int64_t ii = 0; ii < n; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        p.s[i] += step_map * p.u[i];
        p.x[i] = h * p.s[i];
    }
}

void update_real_positions(Particles& p, const Cell& cell) {
    const Mat3 h = cell.h();
    const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
    for (std::int64_t ii = 0; ii < n; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        p.x[i] = h * p.s[i];
    }
}

} // namespace flowarrest::sim

// Conservation laws of the undamped model in a fixed periodic cell.
#include "support/scenes.hpp"

#include "sim/cell_driver.hpp"
#include "sim/observables.hpp"
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace flowarrest::sim;

namespace {

std::unique_ptr<CellDriver> at_rest() {
    return std::make_unique<PrescribedDeformation>(PrescribedDeformation::none());
}

SimulationParams elastic(double dt, double mu_s) {
    SimulationParams p;
    p.dt = dt;
    p.contact.gamma_n = 0.0;
    p.contact.gamma_t = 0.0;
    p.contact.mu_s = mu_s;
    return p;
}

double total_energy(const Simulation& sim) {
    return translational_kinetic_energy(sim.particles()) +
           rotational_kinetic_energy(sim.particles()) + sim.force_sums().potential_energy;
}

// Largest |E(t) - E(0)| over a run of `time` units.
double max_energy_error(const Particles& p, const Cell& cell, double dt, double time) {
    Simulation sim(p, cell, elastic(dt, 0.0), at_rest());
    const double e0 = total_energy(sim);
    double worst = 0.0;
    const long steps = std::lround(time / dt);
    for (long k = 0; k < steps; ++k) {
        sim.step();
        worst = std::max(worst, std::abs(total_energy(sim) - e0));
    }
    return worst;
}

} // namespace

TEST(Conservation, EnergyDriftOfElasticGasIsBoundedOver1e5Steps) {
    auto gas = flowarrest::testing::make_gas(128, 0.3, 31, 0.02);
    Simulation sim(gas.particles, gas.cell, elastic(0.02, 0.0), at_rest());
    const double e0 = total_energy(sim);
    double worst = 0.0;
    for (long k = 0; k < 100000; ++k) {
        sim.step();
        worst = std::max(worst, std::abs(total_energy(sim) - e0) / e0);
    }
    std::printf("elastic gas, dt 0.02, 1e5 steps: max |E - E0| / E0 = %.3e\n", worst);
    // Measured 6.9e-5 (~ (w0 dt)^2 / 8 with w0 = sqrt(k_n/m_eff) ~ 1.4, over ~2e4
    // collisions); the bound is 10x the (w0 dt)^2 / 8 estimate.
    EXPECT_LT(worst, 1e-3);
}

TEST(Conservation, EnergyErrorFallsAsDtSquared) {
    // In a gas the largest error comes from whichever collision is hardest, which changes
    // with dt (chaos), so the order is measured where no contact opens or closes: a
    // compressed crystal whose contacts stay harmonic. Velocity Verlet then has an energy
    // error of exactly second order.
    const auto crystal = flowarrest::testing::compressed_fcc(4, 0.95, 1e-3);
    const double e_coarse = max_energy_error(crystal.particles, crystal.cell, 0.04, 400.0);
    const double e_mid = max_energy_error(crystal.particles, crystal.cell, 0.02, 400.0);
    const double e_fine = max_energy_error(crystal.particles, crystal.cell, 0.01, 400.0);
    std::printf("compressed fcc: max |E - E0| at dt 0.04, 0.02, 0.01 = %.3e %.3e %.3e\n", e_coarse,
                e_mid, e_fine);
    // Halving dt divides the error by 4 (measured 4.006 and 4.001); 5% allows the next
    // order, (w dt)^2 relative, at dt = 0.04 with the crystal's top frequency w ~ 4.
    EXPECT_NEAR(e_coarse / e_mid, 4.0, 0.2);
    EXPECT_NEAR(e_mid / e_fine, 4.0, 0.2);
}

TEST(Conservation, LinearMomentumIsConservedToRoundOff) {
    for (double mu_s : {0.0, 0.5}) {
        auto gas = flowarrest::testing::make_gas(200, 0.3, 32, 0.03, 0.05);
        SimulationParams params = elastic(0.02, mu_s);
        params.contact.gamma_n = 0.5; // dissipation does not matter for momentum
        params.contact.gamma_t = 0.25;
        Simulation sim(gas.particles, gas.cell, params, at_rest());
        double scale = 0.0;
        for (std::size_t i = 0; i < sim.particles().size(); ++i)
            scale += sim.particles().mass[i] * sim.particles().u[i].norm();
        const Vec3 p0 = total_momentum(sim.particles(), sim.cell());
        sim.run(5000);
        const Vec3 p1 = total_momentum(sim.particles(), sim.cell());
        // Pair forces cancel exactly (+F on i, -F on j): only the summation order of
        // O(N) terms of size `scale` remains. 1e-13 of it is ~100 ulps.
        EXPECT_LT((p1 - p0).norm(), 1e-13 * scale) << "mu_s " << mu_s;
    }
}

TEST(Conservation, AngularMomentumOfAnIsolatedFrictionalClusterIsConserved) {
    // Eight spheres colliding in the middle of a large box (no boundary crossing), with
    // friction and spin but no damping. With torques applied at the contact point, arms sum
    // to |r_ij| and the pair torque balances r_ij x F exactly.
    Particles p = make_polydisperse({8, 0.1, 1.0}, 33);
    const Cell cell = Cell::cube(40.0);
    const double a = 1.15;
    int k = 0;
    for (int ix = 0; ix < 2; ++ix)
        for (int iy = 0; iy < 2; ++iy)
            for (int iz = 0; iz < 2; ++iz, ++k) {
                const auto i = static_cast<std::size_t>(k);
                p.s[i] =
                    Vec3(0.5, 0.5, 0.5) + cell.to_scaled(a * Vec3(ix - 0.5, iy - 0.5, iz - 0.5));
                p.u[i] = -0.2 * Vec3(ix - 0.5, iy - 0.5, iz - 0.5) +
                         0.05 * Vec3(std::sin(k), std::cos(2 * k), std::sin(3 * k));
                p.omega[i] = 0.3 * Vec3(std::cos(k), std::sin(5 * k), std::cos(7 * k));
            }
    for (TorqueArm arm : {TorqueArm::contact_point, TorqueArm::radius}) {
        SimulationParams params = elastic(0.005, 0.8);
        params.contact.torque_arm = arm;
        Simulation sim(p, cell, params, at_rest());
        const Vec3 l0 = total_angular_momentum(sim.particles(), sim.cell());
        double max_error = 0.0;
        for (int step = 0; step < 4000; ++step) {
            sim.step();
            max_error = std::max(max_error,
                                 (total_angular_momentum(sim.particles(), sim.cell()) - l0).norm());
        }
        const double scale = 8 * 20.0 * 0.2; // N m |x| |u|, about the size of each term
        if (arm == TorqueArm::contact_point) {
            EXPECT_LT(max_error, 1e-13 * scale); // round-off
        } else {
            // LAMMPS gran/hooke arms (R_i, R_j) exceed |r_ij| by delta: the pair torque
            // -delta n x F_t breaks conservation at O(delta |F_t| t), visibly above round-off.
            EXPECT_GT(max_error, 1e-10 * scale);
        }
    }
}

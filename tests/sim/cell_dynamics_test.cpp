#include "common/errors.hpp"
#include "support/scenes.hpp"

#include "sim/cell_dynamics.hpp"
#include "sim/observables.hpp"
#include "sim/preparation.hpp"
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace flowarrest::sim;

namespace {

// Elastic frictionless packing above jamming, at rest: the start of the cell tests.
struct Packing {
    Particles particles;
    Cell cell;
    double pressure;
};
Packing elastic_packing(long n, double phi, std::uint64_t seed) {
    SimulationParams prep;
    prep.contact.mu_s = 0.0;
    prep.contact.gamma_n = 0.5;
    auto sim = flowarrest::testing::make_dense(n, phi, seed, prep, 2000);
    sim->set_drag(0.5);
    sim->run(3000);
    return {sim->particles(), sim->cell(), stress_invariants(sim->stress()).p};
}

SimulationParams elastic(double dt) {
    SimulationParams p;
    p.dt = dt;
    p.contact.mu_s = 0.0;
    p.contact.gamma_n = 0.0;
    p.contact.gamma_t = 0.0;
    p.sort_interval = 0;
    return p;
}

double conserved(const Simulation& sim, const ParrinelloRahman& pr) {
    return translational_kinetic_energy(sim.particles()) + sim.force_sums().potential_energy +
           pr.cell_kinetic_energy(sim.cell()) + pr.cell_potential_energy(sim.cell());
}

// Largest |H(t) - H(0)| over `time` for an elastic packing driven by S.
double max_h_error(const Packing& pk, const Mat3& S, double W, double dt, double time,
                   ReferencePolicy policy = ReferencePolicy::fixed) {
    CellDynamicsParams cp;
    cp.applied_stress = S;
    cp.mass_w = W;
    cp.reference = policy;
    auto driver = std::make_unique<ParrinelloRahman>(cp, pk.cell.h());
    const ParrinelloRahman* pr = driver.get();
    Simulation sim(pk.particles, pk.cell, elastic(dt), std::move(driver));
    const double h0 = conserved(sim, *pr);
    double worst = 0.0;
    const long steps = std::lround(time / dt);
    for (long k = 0; k < steps; ++k) {
        sim.step();
        worst = std::max(worst, std::abs(conserved(sim, *pr) - h0));
    }
    return worst;
}

} // namespace

TEST(ParrinelloRahman, ConservedQuantityOfAnElasticSystemHasSecondOrderError) {
    // METHOD.md 4.3: with elastic normal springs only, H = K + U + W/2 sum L_ab^2 + p_a V
    // + tr(Sigma h^T h)/2 is conserved by the continuous dynamics, for any S. A compressed
    // crystal keeps every contact (no contact opens or closes, which would add the
    // irregular errors of a gas), so the order of the integrator shows cleanly.
    const auto crystal = flowarrest::testing::compressed_fcc(4, 0.95, 1e-3);
    Simulation probe(crystal.particles, crystal.cell, elastic(0.02),
                     std::make_unique<PrescribedDeformation>(PrescribedDeformation::none()));
    const double p0 = stress_invariants(probe.stress()).p;
    Packing pk{crystal.particles, crystal.cell, p0};
    // Off-balance applied stress: 5% more pressure, shear and normal-stress differences.
    Mat3 S = 1.05 * p0 * Mat3::Identity();
    S(0, 1) = S(1, 0) = 0.05 * p0;
    S(1, 2) = S(2, 1) = -0.02 * p0;
    S(0, 0) += 0.02 * p0;
    S(2, 2) -= 0.02 * p0;
    const double W = 2000.0;
    const double coarse = max_h_error(pk, S, W, 0.02, 200.0);
    const double fine = max_h_error(pk, S, W, 0.01, 200.0);
    const double finer = max_h_error(pk, S, W, 0.005, 200.0);
    std::printf("PR conserved quantity: max |H - H0| at dt 0.02, 0.01, 0.005 = %.3e %.3e %.3e "
                "(ratios %.2f %.2f)\n",
                coarse, fine, finer, coarse / fine, fine / finer);
    // Scale of the exchanged energy: p_a dV ~ 0.05 p V; the error must be far below it.
    const double scale = 0.05 * p0 * crystal.cell.volume();
    EXPECT_LT(coarse, 1e-3 * scale);
    // Second order: halving dt divides the error by 4 (measured 4.00 and 4.00).
    EXPECT_NEAR(coarse / fine, 4.0, 0.2);
    EXPECT_NEAR(fine / finer, 4.0, 0.2);
}

TEST(ParrinelloRahman, AtRestTheCauchyStressIsThePushedForwardPk2Stress) {
    // METHOD.md 8.3: a jammed packing under fixed S relaxes (contact and cell damping) to
    // sigma - p_a I = J^-1 F (S - p_a I) F^T, F = h h0^-1.
    const Packing pk = elastic_packing(250, 0.68, 62);
    Mat3 S = pk.pressure * Mat3::Identity();
    S(0, 1) = S(1, 0) = 0.05 * pk.pressure;
    CellDynamicsParams cp;
    cp.applied_stress = S;
    cp.mass_w = 500.0;
    cp.damping = 0.05;
    auto driver = std::make_unique<ParrinelloRahman>(cp, pk.cell.h());
    SimulationParams params = elastic(0.02);
    params.contact.gamma_n = 0.5;
    Simulation sim(pk.particles, pk.cell, params, std::move(driver));
    sim.run(60000);
    const Mat3 F = sim.cell().h() * pk.cell.h().inverse();
    const double J = F.determinant();
    const double p_a = S.trace() / 3.0;
    const Mat3 expected =
        p_a * Mat3::Identity() + F * (S - p_a * Mat3::Identity()) * F.transpose() / J;
    const Mat3 measured = sim.stress();
    std::printf("balance: |sigma - expected| / p_a = %.3e, KE = %.3e\n",
                (measured - expected).norm() / p_a, translational_kinetic_energy(sim.particles()));
    // METHOD.md 8.3's criterion: 1e-6 relative, once the kinetic energy has decayed.
    // (The pressure itself is not p_a: J^-1 F S' F^T has a trace once F != I.)
    EXPECT_LT((measured - expected).norm(), 1e-6 * p_a);
    EXPECT_GT((F - Mat3::Identity()).norm(), 1e-3); // the cell did deform to get there
}

TEST(ParrinelloRahman, CurrentReferenceControlsTheCauchyStress) {
    const Packing pk = elastic_packing(200, 0.68, 63);
    Mat3 S = 0.8 * pk.pressure * Mat3::Identity();
    S(0, 1) = S(1, 0) = 0.04 * pk.pressure;
    CellDynamicsParams cp;
    cp.applied_stress = S;
    cp.mass_w = 500.0;
    cp.damping = 0.05;
    cp.reference = ReferencePolicy::current;
    SimulationParams params = elastic(0.02);
    params.contact.gamma_n = 0.5;
    Simulation sim(pk.particles, pk.cell, params,
                   std::make_unique<ParrinelloRahman>(cp, pk.cell.h()));
    sim.run(60000);
    EXPECT_LT((sim.stress() - S).norm(), 1e-6 * S.trace() / 3.0);
}

TEST(ParrinelloRahman, DrivingForceKeepsTheCellUpperTriangular) {
    CellDynamicsParams cp;
    cp.applied_stress = CellDynamicsParams::paper_stress(1e-4, 3e-5);
    ParrinelloRahman pr(cp, 10.0 * Mat3::Identity());
    Cell cell(10.0 * Mat3::Identity());
    Mat3 sigma = Mat3::Random();
    sigma = 0.5 * (sigma + sigma.transpose());
    const Mat3 f = pr.driving_force(cell, sigma);
    EXPECT_EQ(f(1, 0), 0.0);
    EXPECT_EQ(f(2, 0), 0.0);
    EXPECT_EQ(f(2, 1), 0.0);
    // At h = h0 the shear target is V0 tau_a.
    EXPECT_NEAR(f(0, 1), 1000.0 * (sigma(0, 1) - 3e-5), 1e-12);
}

TEST(ParrinelloRahman, InvalidParametersAreNamed) {
    CellDynamicsParams cp;
    cp.mass_w = -1;
    EXPECT_THROW(ParrinelloRahman(cp, Mat3::Identity()), flowarrest::ConfigError);
    cp = {};
    cp.applied_stress(0, 1) = 1.0; // not symmetric
    EXPECT_THROW(ParrinelloRahman(cp, Mat3::Identity()), flowarrest::ConfigError);
    cp = {};
    cp.damping = -0.1;
    try {
        ParrinelloRahman pr(cp, Mat3::Identity());
        FAIL();
    } catch (const flowarrest::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("damping"), std::string::npos);
    }
}

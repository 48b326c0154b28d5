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
    // docs/method.md section 4.3: with elastic normal springs only, H = K + U + W/2 sum L_ab^2 + p_a V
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
    // docs/method.md section 8.3: a jammed packing under fixed S relaxes (contact and cell damping) to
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
    // docs/method.md section 8.3's criterion: 1e-6 relative, once the kinetic energy has decayed.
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

namespace {
// Relaxes an elastic packing under S in the given mode (contact and cell drag) and returns the
// final simulation; the cell and particles are then at rest to round-off.
std::unique_ptr<Simulation> relaxed_under(const Packing& pk, const Mat3& S, ControlMode mode,
                                          bool quench = false, long steps = 200000) {
    CellDynamicsParams cp;
    cp.applied_stress = S;
    cp.mass_w = 500.0;
    cp.damping = 0.05;
    cp.control = mode;
    cp.volume_quench = quench ? VolumeQuench::always : VolumeQuench::off;
    SimulationParams params = elastic(0.02);
    params.contact.gamma_n = 0.5;
    auto sim = std::make_unique<Simulation>(pk.particles, pk.cell, params,
                                            std::make_unique<ParrinelloRahman>(cp, pk.cell.h()));
    sim->run(steps);
    return sim;
}
} // namespace

TEST(ControlModes, CauchyModeBalancesEveryComponent) {
    // control = cauchy: W dL = V (sigma - S) in all six components, so at rest sigma = S.
    // Tolerance 1e-8 p_a: the residual of the damped relaxation after 60000 steps (the
    // kinetic energy has decayed to round-off; measured ~1e-12).
    const Packing pk = elastic_packing(200, 0.68, 63);
    Mat3 S = 0.8 * pk.pressure * Mat3::Identity();
    S(0, 1) = S(1, 0) = 0.04 * pk.pressure;
    const auto sim = relaxed_under(pk, S, ControlMode::cauchy);
    const double p_a = S.trace() / 3.0;
    std::printf("cauchy balance: |sigma - S| / p_a = %.3e\n", (sim->stress() - S).norm() / p_a);
    EXPECT_LT((sim->stress() - S).norm(), 1e-8 * p_a);
}

TEST(ControlModes, MixedModeBalancesPressureAndShearAndHoldsTheShape) {
    // control = mixed: the volume responds to p - p_a, the xy tilt to sigma_xy - tau_a; the
    // other components of L stay zero, so the cell keeps its shape apart from volume and xy.
    const Packing pk = elastic_packing(200, 0.68, 64);
    Mat3 S = 0.8 * pk.pressure * Mat3::Identity();
    S(0, 1) = S(1, 0) = 0.04 * pk.pressure;
    for (bool quench : {false, true}) {
        const auto sim = relaxed_under(pk, S, ControlMode::mixed, quench);
        const double p_a = S.trace() / 3.0;
        const Mat3 sigma = sim->stress();
        const double p = sigma.trace() / 3.0;
        std::printf("mixed balance (quench %d): |p - p_a| / p_a = %.3e, |sxy - tau_a| / p_a = "
                    "%.3e\n",
                    quench, std::abs(p - p_a) / p_a, std::abs(sigma(0, 1) - S(0, 1)) / p_a);
        EXPECT_LT(std::abs(p - p_a), 1e-8 * p_a);
        EXPECT_LT(std::abs(sigma(0, 1) - S(0, 1)), 1e-8 * p_a);
        // Shape: h = J^(1/3) (h0 + tilt): the diagonal ratios and xz, yz are unchanged.
        const Mat3& h = sim->cell().h();
        const Mat3& h0 = pk.cell.h();
        const double scale = std::cbrt(sim->cell().volume() / pk.cell.volume());
        EXPECT_NEAR(h(0, 0), scale * h0(0, 0), 1e-9 * h0(0, 0));
        EXPECT_NEAR(h(1, 1), scale * h0(1, 1), 1e-9 * h0(0, 0));
        EXPECT_NEAR(h(2, 2), scale * h0(2, 2), 1e-9 * h0(0, 0));
        EXPECT_NEAR(h(0, 2), scale * h0(0, 2), 1e-9 * h0(0, 0));
        EXPECT_NEAR(h(1, 2), scale * h0(1, 2), 1e-9 * h0(0, 0));
        EXPECT_GT(std::abs(h(0, 1) - scale * h0(0, 1)), 1e-4 * h0(0, 0)); // it did tilt
    }
}

TEST(ControlModes, MixedModeConservesEnergyForIsotropicLoad) {
    // With tau_a = 0 the mixed mode has the potential p_a V: H = K + U + cell KE + p_a V is
    // conserved by the continuous dynamics (derivation in docs/simulate.md), here with a
    // separate volume mass too. Second order in dt as for the PK2 form.
    const auto crystal = flowarrest::testing::compressed_fcc(4, 0.95, 1e-3);
    Simulation probe(crystal.particles, crystal.cell, elastic(0.02),
                     std::make_unique<PrescribedDeformation>(PrescribedDeformation::none()));
    const double p0 = stress_invariants(probe.stress()).p;
    auto error_at = [&](double dt) {
        CellDynamicsParams cp;
        cp.applied_stress = 1.05 * p0 * Mat3::Identity();
        cp.mass_w = 2000.0;
        cp.volume_mass_w = 700.0;
        cp.control = ControlMode::mixed;
        auto driver = std::make_unique<ParrinelloRahman>(cp, crystal.cell.h());
        const ParrinelloRahman* pr = driver.get();
        Simulation sim(crystal.particles, crystal.cell, elastic(dt), std::move(driver));
        const double h0 = conserved(sim, *pr);
        double worst = 0.0;
        for (long k = 0; k < std::lround(200.0 / dt); ++k) {
            sim.step();
            worst = std::max(worst, std::abs(conserved(sim, *pr) - h0));
        }
        return worst;
    };
    const double coarse = error_at(0.02), fine = error_at(0.01);
    std::printf("mixed H error at dt 0.02, 0.01: %.3e %.3e (ratio %.2f)\n", coarse, fine,
                coarse / fine);
    EXPECT_LT(coarse, 1e-3 * 0.05 * p0 * crystal.cell.volume());
    EXPECT_NEAR(coarse / fine, 4.0, 0.3);
}

TEST(ControlModes, VolumeQuenchStopsTheCellWhenItMovesAgainstItsForce) {
    // FIRE's power test on the isotropic mode: force and rate of opposite sign zero the rate;
    // the same sign leaves the kick untouched. The xy tilt is never quenched.
    CellDynamicsParams cp;
    cp.applied_stress = CellDynamicsParams::paper_stress(1e-4, 2e-5);
    cp.mass_w = 100.0;
    cp.control = ControlMode::mixed;
    cp.volume_quench = VolumeQuench::always;
    ParrinelloRahman pr(cp, 10.0 * Mat3::Identity());
    Cell cell(10.0 * Mat3::Identity());
    Mat3 L = Mat3::Zero();
    L(0, 0) = L(1, 1) = L(2, 2) = -1e-3; // compressing
    L(0, 1) = -2e-3;
    cell.set_velocity_gradient(L);
    const Mat3 overpressure = 2e-4 * Mat3::Identity(); // p > p_a pushes outward: opposes
    pr.half_kick(cell, overpressure, 0.02);
    EXPECT_EQ(cell.velocity_gradient().trace(), 0.0);
    EXPECT_NE(cell.velocity_gradient()(0, 1), L(0, 1)); // the tilt was kicked, not quenched
    cell.set_velocity_gradient(L);
    const Mat3 underpressure = 0.5e-4 * Mat3::Identity(); // p < p_a: keeps compressing
    pr.half_kick(cell, underpressure, 0.02);
    const double expected = -1e-3 + 0.5 * 0.02 / 100.0 * 1000.0 * (0.5e-4 - 1e-4);
    EXPECT_NEAR(cell.velocity_gradient()(0, 0), expected, 1e-15);
    EXPECT_EQ(cell.velocity_gradient()(0, 0), cell.velocity_gradient()(2, 2));
    EXPECT_EQ(cell.velocity_gradient()(0, 2), 0.0);
    EXPECT_EQ(cell.velocity_gradient()(1, 2), 0.0);
}

TEST(ControlModes, NamesRoundTripAndBadValuesAreNamed) {
    for (auto m : {ControlMode::pk2, ControlMode::cauchy, ControlMode::mixed})
        EXPECT_EQ(control_mode_from_string(to_string(m)), m);
    EXPECT_FALSE(control_mode_from_string("PK2").has_value());
    for (double bad : {-1.0, std::nan("")}) {
        CellDynamicsParams cp;
        cp.volume_damping = bad;
        try {
            ParrinelloRahman pr(cp, Mat3::Identity());
            FAIL();
        } catch (const flowarrest::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("volume damping"), std::string::npos);
        }
        cp = {};
        cp.volume_mass_w = bad;
        EXPECT_THROW(ParrinelloRahman(cp, Mat3::Identity()), flowarrest::ConfigError);
    }
}

TEST(ControlModes, FirstQuenchFiresOnceAndAlwaysFiresEveryTime) {
    // VolumeQuench::first stops the first overshoot (the collapse hitting the jammed
    // packing) and leaves the cell alone afterwards; always repeats the test every half kick.
    for (auto mode : {VolumeQuench::first, VolumeQuench::always}) {
        CellDynamicsParams cp;
        cp.applied_stress = CellDynamicsParams::paper_stress(1e-4, 0.0);
        cp.mass_w = 100.0;
        cp.control = ControlMode::mixed;
        cp.volume_quench = mode;
        cp.volume_quench_count = 1;
        ParrinelloRahman pr(cp, 10.0 * Mat3::Identity());
        Cell cell(10.0 * Mat3::Identity());
        const Mat3 compressing = -1e-3 * Mat3::Identity();
        const Mat3 overpressure = 2e-4 * Mat3::Identity();
        EXPECT_TRUE(pr.quench_armed());
        cell.set_velocity_gradient(compressing);
        pr.half_kick(cell, overpressure, 0.02);
        EXPECT_EQ(cell.velocity_gradient().trace(), 0.0) << to_string(mode);
        cell.set_velocity_gradient(compressing);
        pr.half_kick(cell, overpressure, 0.02);
        if (mode == VolumeQuench::first) {
            EXPECT_FALSE(pr.quench_armed());
            EXPECT_LT(cell.velocity_gradient().trace(), 0.0); // kicked, not quenched
        } else {
            EXPECT_TRUE(pr.quench_armed());
            EXPECT_EQ(cell.velocity_gradient().trace(), 0.0);
        }
    }
    EXPECT_EQ(volume_quench_from_string("first"), VolumeQuench::first);
    EXPECT_FALSE(volume_quench_from_string("1").has_value());
}

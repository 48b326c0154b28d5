#include "common/errors.hpp"
#include "support/scenes.hpp"

#include "sim/cell_driver.hpp"
#include "sim/observables.hpp"
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace flowarrest::sim;
using flowarrest::ConfigError;
using flowarrest::NumericalError;

namespace {
std::unique_ptr<CellDriver> at_rest() {
    return std::make_unique<PrescribedDeformation>(PrescribedDeformation::none());
}

std::string config_error_of(const SimulationParams& params) {
    auto gas = flowarrest::testing::make_gas(50, 0.1, 1, 0.0);
    try {
        Simulation sim(gas.particles, gas.cell, params, at_rest());
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST(Simulation, InvalidParametersNameTheParameterAndValue) {
    SimulationParams p;
    p.dt = 0.0;
    EXPECT_NE(config_error_of(p).find("dt must be > 0 (got 0)"), std::string::npos);
    p = {};
    p.dt = -0.02;
    EXPECT_NE(config_error_of(p).find("dt"), std::string::npos);
    p = {};
    p.contact.k_n = -1;
    EXPECT_NE(config_error_of(p).find("k_n"), std::string::npos);
    p = {};
    p.contact.gamma_n = -0.5;
    EXPECT_NE(config_error_of(p).find("gamma_n"), std::string::npos);
    p = {};
    p.contact.mu_s = -0.1;
    EXPECT_NE(config_error_of(p).find("mu_s must be >= 0 (got -0.1"), std::string::npos);
    p = {};
    p.skin = std::numeric_limits<double>::infinity();
    EXPECT_NE(config_error_of(p).find("skin"), std::string::npos);
    p = {};
    p.inner_skin = -0.01;
    EXPECT_NE(config_error_of(p).find("inner_skin must be >= 0 (got -0.01"), std::string::npos);
    p.inner_skin = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(config_error_of(p).find("inner_skin"), std::string::npos);
    EXPECT_EQ(config_error_of(SimulationParams{}), "");
}

TEST(Simulation, EmptySystemIsAConfigError) {
    EXPECT_THROW(Simulation(Particles{}, Cell::cube(10), SimulationParams{}, at_rest()),
                 ConfigError);
}

TEST(Simulation, FrictionlessSceneKeepsNoHistoryAndNoSpin) {
    SimulationParams params;
    params.contact.mu_s = 0.0;
    auto gas = flowarrest::testing::make_gas(200, 0.3, 3, 0.02, 0.05);
    Simulation sim(gas.particles, gas.cell, params, at_rest());
    const auto spins = sim.particles().omega;
    sim.run(500);
    EXPECT_TRUE(sim.springs().empty());
    EXPECT_GT(sim.force_sums().contacts, 0);
    EXPECT_EQ(sim.particles().omega, spins); // no torque, no rotation integrated
    for (const auto& t : sim.particles().torque)
        EXPECT_EQ(t, Vec3::Zero());
}

TEST(Simulation, FrictionalSceneKeepsOneSpringPerListedPair) {
    SimulationParams params;
    params.contact.mu_s = 0.5;
    auto gas = flowarrest::testing::make_gas(200, 0.3, 3, 0.02);
    Simulation sim(gas.particles, gas.cell, params, at_rest());
    sim.run(500);
    EXPECT_EQ(sim.springs().size(), sim.pairs().size());
    EXPECT_GT(sim.neighbor_rebuilds(), 1);
}

TEST(Simulation, HugeTimeStepIsReportedAsBlownUpWithStepAndParticles) {
    SimulationParams params;
    params.dt = 3.0; // far beyond the contact period 2 pi sqrt(m_eff/k_n) ~ 4.4 / 2
    params.contact.gamma_n = 0.0;
    params.contact.gamma_t = 0.0;
    auto gas = flowarrest::testing::make_gas(100, 0.3, 4, 0.5);
    Simulation sim(gas.particles, gas.cell, params, at_rest());
    try {
        sim.run(2000);
        FAIL() << "the run should have blown up";
    } catch (const NumericalError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("step ", 0), 0u) << what;
        EXPECT_NE(what.find("particle"), std::string::npos) << what;
    }
}

TEST(Simulation, NonFiniteVelocityIsDetectedAtTheNextCheck) {
    SimulationParams params;
    params.finite_check_interval = 10;
    auto gas = flowarrest::testing::make_gas(50, 0.1, 5, 0.0);
    gas.particles.u[7] = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    Simulation sim(gas.particles, gas.cell, params, at_rest());
    try {
        sim.run(10);
        FAIL();
    } catch (const NumericalError& e) {
        EXPECT_NE(std::string(e.what()).find("particle 7"), std::string::npos) << e.what();
    }
}

TEST(Simulation, ConstantShearRateGivesTheShearRateInvariant) {
    auto gas = flowarrest::testing::make_gas(100, 0.1, 6, 0.0);
    Simulation sim(
        gas.particles, gas.cell, SimulationParams{},
        std::make_unique<PrescribedDeformation>(PrescribedDeformation::simple_shear_xy(1e-3)));
    sim.run(100);
    const Mat3& L = sim.cell().velocity_gradient();
    EXPECT_NEAR(shear_rate_invariant(L), 1e-3, 1e-18);
    EXPECT_EQ(volumetric_rate(L), 0.0);
    // h(0,1) grows by rate Ly t exactly (exp of a nilpotent L is exact).
    EXPECT_NEAR(sim.cell().h()(0, 1), 1e-3 * sim.cell().h()(1, 1) * sim.time(), 1e-12);
}

TEST(Simulation, AffineCompressionReachesTheTargetPackingFraction) {
    auto gas = flowarrest::testing::make_gas(300, 0.1, 7, 0.0);
    SimulationParams params;
    params.contact.mu_s = 0.0;
    const long steps = 2000;
    const double rate = std::log(0.5 / 0.1) / (3.0 * steps * params.dt);
    Simulation sim(
        gas.particles, gas.cell, params,
        std::make_unique<PrescribedDeformation>(PrescribedDeformation::isotropic(-rate)));
    sim.run(steps);
    // Fourth-order exponential: relative error per step (rate dt)^5/120, negligible; what
    // remains is round-off accumulated over 2000 products.
    EXPECT_NEAR(packing_fraction(sim.particles(), sim.cell()), 0.5, 1e-10);
}

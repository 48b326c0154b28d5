#include "common/errors.hpp"
#include "support/scenes.hpp"

#include "sim/arrest.hpp"
#include "sim/arrest_run.hpp"

#include <gtest/gtest.h>

using namespace flowarrest::sim;

TEST(ArrestDetector, IgnoresTheTrivialRestAtTheStart) {
    ArrestDetector d;
    // gamma_dot = 0 at t = 0 (L = 0) must not count as arrest.
    EXPECT_FALSE(d.update(0.0, 0.0, 0.05));
    EXPECT_FALSE(d.update(1.0, 1e-10, 0.05));
    EXPECT_FALSE(d.mobile());
    EXPECT_FALSE(d.arrested());
}

TEST(ArrestDetector, FirstCrossingAfterMobilityIsTc) {
    ArrestDetector d;
    d.update(1.0, 2e-6, 0.1); // mobile
    EXPECT_TRUE(d.mobile());
    EXPECT_FALSE(d.update(2.0, 1e-8, 0.3));
    EXPECT_TRUE(d.update(3.0, 5e-10, 0.58));
    EXPECT_EQ(*d.t_c(), 3.0);
    EXPECT_TRUE(d.update(4.0, 1e-6, 0.58)); // stays arrested: t_c is the first crossing
    EXPECT_EQ(*d.t_c(), 3.0);
}

TEST(ArrestDetector, DenseStateAlsoMakesTheSearchStart) {
    ArrestDetector d;
    EXPECT_TRUE(d.update(10.0, 1e-12, 0.51)); // phi > 0.5 counts as mobile
    EXPECT_EQ(*d.t_c(), 10.0);
}

TEST(ArrestDetector, SustainedArrestNeedsTheWholeHoldBelowThreshold) {
    ArrestParams p;
    p.sustain_time = 100.0;
    ArrestDetector d(p);
    d.update(0.0, 1e-5, 0.1);
    d.update(10.0, 1e-10, 0.6); // first crossing
    d.update(50.0, 1e-8, 0.6);  // back above
    d.update(60.0, 1e-10, 0.6); // below again from 60
    d.update(150.0, 1e-10, 0.6);
    EXPECT_FALSE(d.t_c_sustained().has_value());
    d.update(160.0, 1e-10, 0.6);
    ASSERT_TRUE(d.t_c_sustained().has_value());
    EXPECT_EQ(*d.t_c_sustained(), 60.0);
    EXPECT_EQ(*d.t_c(), 10.0);
    // State round trip (checkpoints).
    ArrestDetector e(p);
    e.restore(d.state());
    EXPECT_EQ(*e.t_c(), 10.0);
    EXPECT_EQ(*e.t_c_sustained(), 60.0);
}

TEST(ArrestDetector, ValidateNamesParameters) {
    ArrestParams p;
    p.gamma_dot_min = 0.0;
    EXPECT_NE(p.validate().at(0).find("gamma_dot_min"), std::string::npos);
}

TEST(RunConfig, RunawayWidthFactorMustLeaveRoomForTheNeighbourList) {
    // The list needs a width above twice its range, so a factor <= 2 could never stop a run
    // before the list fails; 2.2 (the default) is accepted.
    RunConfig c;
    EXPECT_TRUE(c.validate().empty());
    c.runaway_width_factor = 2.0;
    const auto problems = c.validate();
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].find("runaway_width_factor"), std::string::npos);
}

// The cell masses' unit N m l^2 (docs/simulate.md, "The cell masses against N"): with a
// reference size the length is fixed and the masses grow as N exactly; with 0 it is the run's
// own jammed edge, l ~ N^(1/3), and the masses grow as N^(5/3). At the reference size the two
// must agree bit for bit (the default's runs at N = 1000 did not change with the option).
TEST(RunConfig, CellMassesScaleWithNAgainstTheReferenceSize) {
    RunConfig c;
    c.n = 1000;
    const double w1000 = ArrestRun::cell_mass(c), wv1000 = ArrestRun::volume_mass(c);
    c.mass_reference_n = 0;
    EXPECT_EQ(ArrestRun::cell_mass(c), w1000);
    EXPECT_EQ(ArrestRun::volume_mass(c), wv1000);
    c.n = 8000;
    EXPECT_NEAR(ArrestRun::volume_mass(c) / wv1000, 32.0, 32.0 * 1e-12); // 8^(5/3)
    c.mass_reference_n = 1000;
    EXPECT_NEAR(ArrestRun::volume_mass(c) / wv1000, 8.0, 8.0 * 1e-12);
    EXPECT_NEAR(ArrestRun::cell_mass(c) / w1000, 8.0, 8.0 * 1e-12);
    c.mass_reference_n = -1;
    const auto problems = c.validate();
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].find("mass_reference_n"), std::string::npos);
}

TEST(ArrestRun, RunawayFlowEndsCensoredAndRefusesExtension) {
    // 200 spheres far above mu_c (tau_a = 0.4 p_a): the stress-controlled cell stretches
    // without bound; measured, the run ends as a runaway at t = 2113 of 1e4 (about 2 s).
    RunConfig c;
    c.n = 200;
    c.sim.contact.mu_s = 1.0;
    c.tau_a = 4e-5;
    c.t_max = 1e4;
    flowarrest::testing::use_legacy_pk2_cell(c); // the mixed default has steady flow instead
    ArrestRun run(c);
    run.advance();
    const RunResult r = run.result();
    ASSERT_TRUE(run.finished());
    EXPECT_TRUE(r.runaway);
    EXPECT_FALSE(r.arrested);
    EXPECT_LT(r.t_end, c.t_max);
    // Extending it is refused, and leaves its t_max as it was.
    EXPECT_THROW(run.extend(2e4), flowarrest::ConfigError);
    EXPECT_EQ(run.result().t_max, c.t_max);
}

// The paper's protocol at reduced size: a dilute start compressed by the applied pressure.
#include "sim/arrest_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace flowarrest::sim;

TEST(StressControl, DiluteFrictionalSystemCompressesToTheAppliedPressureAndArrests) {
    // tau_a = 0, mu_s = 1, N = 300 from phi = 0.05 at p_a = 1e-4 (with a weak cell drag, which
    // lets gamma_dot reach the PRL's 1e-9 within t_max at this N: docs/simulate.md). Expected (PRL): phi near 0.59 at high friction, arrest.
    RunConfig c;
    c.n = 300;
    c.sim.contact.mu_s = 1.0;
    c.tau_a = 0.0;
    c.t_max = 3e4;
    c.cell_damping = 0.01;
    c.seed = 7;
    ArrestRun run(c);
    run.advance();
    const RunResult r = run.result();
    ASSERT_TRUE(r.arrested) << "t_end " << r.t_end;
    const RunSample& last = run.samples().back();
    std::printf("tau_a = 0: t_c %.1f, phi %.4f, p/p_a %.5f, Z %.2f, gamma_dot %.2e\n", r.t_c, r.phi,
                last.p / c.p_a, r.Z, last.gamma_dot);
    // At arrest the cell is nearly at rest: the measured pressure is the applied one to
    // the size of the residual stress fluctuations (below 1% at this N, measured 0.1%).
    EXPECT_NEAR(last.p, c.p_a, 0.01 * c.p_a);
    EXPECT_LT(last.gamma_dot, c.arrest.gamma_dot_min);
    // gamma_dot fell by orders of magnitude from its peak during the collapse.
    double peak = 0.0;
    for (const auto& s : run.samples())
        peak = std::max(peak, s.gamma_dot);
    EXPECT_GT(peak / last.gamma_dot, 1e4);
    // Frictional random packing: phi between random loose (0.55) and close (0.64) packing.
    EXPECT_GT(r.phi, 0.55);
    EXPECT_LT(r.phi, 0.62);
    // The run stopped at arrest and did not integrate on to t_max.
    EXPECT_LT(r.t_end, c.t_max);
    EXPECT_NEAR(r.t_end, r.t_c, c.sim.dt);
    EXPECT_LT(std::abs(r.mu), 0.05); // isotropic load: no shear stress to speak of
}

TEST(StressControl, LowShearArrestsHighShearFlowsAndDensityIgnoresIt) {
    // The PRL's Fig. 2(a,b) at reduced size (docs/simulate.md shows the figure at N = 500):
    // one starting state, mu_s = 1, tau_a well below and well above the critical stress.
    // mu = tau/p ~ 2.3 tau_a/p_a here (reference cell = the dilute cube), so tau_a = 0.5e-5
    // gives mu ~ 0.11 and 3e-5 gives mu ~ 0.4, either side of mu_c = 0.35 (PRL).
    auto run_to = [](double tau_a) {
        RunConfig c;
        c.n = 300;
        c.sim.contact.mu_s = 1.0;
        c.tau_a = tau_a;
        c.t_max = 6000.0;
        c.cell_damping = 0.01;
        c.seed = 5;
        ArrestRun run(c);
        run.advance();
        return run.samples();
    };
    const auto low = run_to(0.5e-5);
    const auto high = run_to(3e-5);
    const auto& low_end = low.back();
    const auto& high_end = high.back();
    std::printf("t %.0f: low tau gamma_dot %.2e phi %.4f mu %.3f; high tau gamma_dot %.2e phi %.4f "
                "mu %.3f\n",
                low_end.t, low_end.gamma_dot, low_end.phi, low_end.mu, high_end.gamma_dot,
                high_end.phi, high_end.mu);
    // Flow: a steady nonzero strain rate over the last decade (every sample above 1e-6).
    for (const auto& s : high) {
        if (s.t > 600.0) {
            EXPECT_GT(s.gamma_dot, 1e-6) << "t " << s.t;
        }
    }
    // Arrest or creep: orders of magnitude below the flowing rate (measured ~1e-8 vs ~6e-5).
    EXPECT_LT(low_end.gamma_dot, 1e-3 * high_end.gamma_dot);
    // Density hardly depends on the shear stress (PRL Fig. 2b): within 0.02.
    EXPECT_NEAR(low_end.phi, high_end.phi, 0.02);
    EXPECT_LT(low_end.mu, 0.3);
    EXPECT_GT(high_end.mu, 0.3);
}

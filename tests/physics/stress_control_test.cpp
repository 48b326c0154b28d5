// The paper's protocol at reduced size: a dilute start compressed by the applied pressure.
#include "support/scenes.hpp"

#include "sim/arrest_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace flowarrest::sim;

TEST(StressControl, DiluteFrictionalSystemCompressesToTheAppliedPressureAndArrests) {
    // tau_a = 0, mu_s = 1, N = 300 from phi = 0.05 at p_a = 1e-4 (with a weak cell drag, which
    // lets gamma_dot reach the PRL's 1e-9 within t_max at this N: docs/simulate.md). Expected
    // (PRL): phi near 0.59 at high friction, arrest.
    RunConfig c;
    c.n = 300;
    c.sim.contact.mu_s = 1.0;
    c.tau_a = 0.0;
    c.t_max = 3e4;
    c.cell_damping = 0.01;
    c.seed = 7;
    flowarrest::testing::use_legacy_pk2_cell(c);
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
    // gamma_dot fell by orders of magnitude from its peak during the collapse. The peak is
    // ~1e-5 and the arrest threshold 1e-9, so the fall is about 4 decades by construction;
    // 3.5 decades leaves room for another rounding of the same run (the sanitizer build,
    // -O2 without -march=native, followed another trajectory that fell 3.98 decades).
    double peak = 0.0;
    for (const auto& s : run.samples())
        peak = std::max(peak, s.gamma_dot);
    EXPECT_GT(peak / last.gamma_dot, std::pow(10.0, 3.5));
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
        flowarrest::testing::use_legacy_pk2_cell(c);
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

namespace {
// Largest drop of phi below its running maximum once phi has first reached 0.5 (issue 9's
// rebound criterion); 0 if phi never got there.
double rebound_after_half(const std::vector<RunSample>& samples) {
    double running_max = -1.0, worst = 0.0;
    for (const auto& s : samples) {
        if (running_max < 0.0 && s.phi < 0.5)
            continue;
        running_max = std::max(running_max, s.phi);
        worst = std::max(worst, running_max - s.phi);
    }
    return worst;
}

RunConfig default_cell_run(double tau_over_p, double t_max, std::uint64_t seed) {
    RunConfig c; // the default cell: mixed control, light shear mass, quenched volume
    c.n = 300;
    c.sim.contact.mu_s = 1.0;
    c.tau_a = tau_over_p * c.p_a;
    c.t_max = t_max;
    c.seed = seed;
    c.cell_mass_factor = 0.3;
    c.arrest.gamma_dot_min = 1e-7; // the small scenes' threshold (docs/simulate.md)
    c.sampling = Sampling::linear;
    c.sample_interval = 10.0;
    return c;
}
} // namespace

TEST(StressControl, DefaultCellCollapsesWithoutRebound) {
    // Issue 9: after phi first reaches 0.5 it never falls more than 0.005 below its running
    // maximum. The heavy volume cell of the earlier default (W_v = N m l^2) without the
    // quench rebounds, which shows the criterion can fail; the light default volume
    // (0.01 N m l^2) does not rebound even unquenched (docs/simulate.md).
    RunConfig c = default_cell_run(0.1, 3000.0, 3);
    c.hold_time = 500.0;
    ArrestRun quenched(c);
    quenched.advance();
    c.volume_quench = VolumeQuench::off;
    ArrestRun light_free(c);
    light_free.advance();
    c.volume_mass_factor = 1.0;
    ArrestRun heavy_free(c);
    heavy_free.advance();
    const double with = rebound_after_half(quenched.samples());
    const double light = rebound_after_half(light_free.samples());
    const double heavy = rebound_after_half(heavy_free.samples());
    std::printf("rebound after phi = 0.5: default %.4f, unquenched %.4f, heavy unquenched %.4f\n",
                with, light, heavy);
    EXPECT_LE(with, 0.005);
    EXPECT_LE(light, 0.005);
    EXPECT_GT(heavy, 0.02);
}

TEST(StressControl, DefaultCellFlowsSteadilyAtTheAppliedStress) {
    // Far above mu_c (tau_a = 0.5 p_a, mu_s = 1) the mixed cell reaches a steady shear flow:
    // no runaway, no arrest, gamma_dot over the last half within a factor 2 of its median
    // (N = 300 is noisier than the factor 1.5 asked at N = 1000), and the applied stress
    // recovered by the time means of p and sigma_xy (docs/simulate.md has N = 1000).
    ArrestRun run(default_cell_run(0.5, 8000.0, 4));
    run.advance();
    const RunResult r = run.result();
    ASSERT_FALSE(r.runaway);
    ASSERT_FALSE(r.arrested);
    std::vector<double> rates;
    double sxy = 0.0, p = 0.0;
    for (const auto& s : run.samples())
        if (s.t >= 4000.0) {
            rates.push_back(s.gamma_dot);
            sxy += s.cauchy(0, 1);
            p += s.p;
        }
    std::sort(rates.begin(), rates.end());
    const double median = rates[rates.size() / 2];
    const double n = static_cast<double>(rates.size());
    std::printf("flow: median gamma_dot %.3e, range %.3e..%.3e, <sxy>/tau_a %.4f, <p>/p_a "
                "%.4f\n",
                median, rates.front(), rates.back(), sxy / n / run.config().tau_a,
                p / n / run.config().p_a);
    EXPECT_GT(rates.front(), median / 2.0);
    EXPECT_LT(rates.back(), median * 2.0);
    // The cell balances p on average (no quench after the collapse, so no bias), and
    // sigma_xy up to the inertia of the tilt: W dg/dt = V (sigma_xy - tau_a), and the flow
    // still slows over this window (its relaxation time W / (V d sigma_xy / d gamma_dot) is
    // thousands of tau0), which measured +10-14% at N = 300 and +3% at N = 1000.
    EXPECT_NEAR(p / n, run.config().p_a, 0.05 * run.config().p_a);
    EXPECT_NEAR(sxy / n, run.config().tau_a, 0.2 * run.config().tau_a);
}

TEST(StressControl, IsotropicLoadIsNotCalledArrestedWhileItStillCompacts) {
    // Under mixed control and tau_a = 0 the deviatoric rate is |L_xy| alone, driven only by
    // stress noise: read with the PRL's first crossing it called packings arrested that went
    // on compacting (measured with a lighter cell: t_c = 956 at phi = 0.557, Z = 0.56). The
    // default test (below the threshold for 100 tau0) must find t_c only once the volume has
    // stopped: phi at t_c within 0.002 of phi 1000 tau0 later. Threshold 3e-7: at N = 300
    // the rate of an arrested packing hovers near 1e-7 (measured), the threshold of the
    // N = 1000 scenes.
    RunConfig c = default_cell_run(0.0, 6000.0, 3);
    c.arrest.gamma_dot_min = 3e-7;
    c.hold_time = 1000.0;
    ArrestRun run(c);
    run.advance();
    const RunResult r = run.result();
    ASSERT_TRUE(r.arrested);
    const double phi_end = run.samples().back().phi;
    std::printf("tau_a = 0: t_c %.0f (first crossing %.0f), phi at t_c %.5f, 1000 later %.5f\n",
                r.t_c, r.t_c_first_crossing, r.phi, phi_end);
    EXPECT_NEAR(r.phi, phi_end, 0.002);
    EXPECT_GT(r.phi, 0.55);
    EXPECT_GE(r.t_c, r.t_c_first_crossing);
}

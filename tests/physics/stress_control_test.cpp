// The paper's protocol at reduced size: a dilute start compressed by the applied pressure.
#include "sim/arrest_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace flowarrest::sim;

TEST(StressControl, DiluteFrictionalSystemCompressesToTheAppliedPressureAndArrests) {
    // tau_a = 0, mu_s = 1, N = 300 from phi = 0.05 at p_a = 1e-4 (small.ini's weak cell drag,
    // docs/simulate.md). Expected (PRL): phi near 0.59 at high friction, arrest.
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

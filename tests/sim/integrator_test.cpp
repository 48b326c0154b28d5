// The fused integration passes (sim/integrator.hpp: kick_and_drift,
// kick_particles_and_kinetic_sum) against the unfused reference of the same step: drift()
// (Eigen's 3x3 products) after the kick, NeighborList::needs_rebuild, kinetic_stress_sum.
#include "sim/integrator.hpp"
#include "sim/neighbor_list.hpp"
#include "sim/observables.hpp"
#include "sim/particles.hpp"
#include "sim/thread_team.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <random>

using namespace flowarrest::sim;

namespace {

// n particles with random s in [0, 1)^3, u, omega, forces and torques of order 1 (a dense
// flowing state's scale), in a sheared, compressed triclinic cell.
struct State {
    Particles p;
    Cell cell;
};
State random_state(long n, unsigned seed, bool sheared) {
    State st{make_polydisperse({n, 0.1, 1.0}, seed), Cell()};
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
    for (std::size_t i = 0; i < st.p.size(); ++i) {
        st.p.s[i] = Vec3(unit(rng), unit(rng), unit(rng));
        st.p.u[i] = Vec3(sym(rng), sym(rng), sym(rng));
        st.p.omega[i] = Vec3(sym(rng), sym(rng), sym(rng));
        st.p.force[i] = Vec3(sym(rng), sym(rng), sym(rng));
        st.p.torque[i] = Vec3(sym(rng), sym(rng), sym(rng));
    }
    Mat3 h;
    h << 12.0, 1.5, -0.7, 0.0, 11.0, 0.4, 0.0, 0.0, 13.0;
    Mat3 L = Mat3::Zero();
    if (sheared) // upper triangular, as the stress-controlled cell's
        L << -1e-3, 2e-3, 5e-4, 0.0, 4e-4, -3e-4, 0.0, 0.0, 6e-4;
    st.cell = Cell(h, L);
    update_real_positions(st.p, st.cell);
    return st;
}

double rel_diff(const Vec3& a, const Vec3& b) { return (a - b).norm() / std::max(b.norm(), 1e-300); }

} // namespace

TEST(Integrator, FusedKickAndDriftIsTheKickThenTheDrift) {
    for (bool sheared : {false, true})
        for (bool rotate : {false, true}) {
            State a = random_state(300, 5, sheared), b = a;
            const double dt = 0.02;
            const DriftPlan plan = plan_drift(a.cell, dt, 1);
            NeighborList::DisplacementTest none; // rebuild_now: no displacement test
            const bool moved = kick_and_drift(a.p, a.cell, plan, dt, rotate, none);
            EXPECT_FALSE(moved);
            kick_particles(b.p, b.cell.velocity_gradient(), dt, rotate);
            drift(b.p, b.cell, dt, 1);
            EXPECT_EQ(a.cell.h(), b.cell.h()) << "the same cell matrix, bit for bit";
            // Reference: the same operations with Eigen's products (their own evaluation
            // order); 1e-14 relative is a few ulps of the O(1) values after two products.
            for (std::size_t i = 0; i < a.p.size(); ++i) {
                ASSERT_LT(rel_diff(a.p.u[i], b.p.u[i]), 1e-14) << i;
                ASSERT_LT(rel_diff(a.p.s[i], b.p.s[i]), 1e-14) << i;
                ASSERT_LT(rel_diff(a.p.x[i], b.p.x[i]), 1e-14) << i;
                ASSERT_EQ(a.p.omega[i], b.p.omega[i]) << i; // one multiply-add either way
                if (!rotate) {
                    ASSERT_EQ(a.p.omega[i], random_state(300, 5, sheared).p.omega[i]);
                }
            }
        }
}

TEST(Integrator, FusedDisplacementTestDecidesAsNeedsRebuild) {
    // Build a list, then move one particle by less and by more than half the skin: the fused
    // pass and needs_rebuild must agree on both, in a sheared cell (strain uses up skin too).
    for (double speed : {0.5, 4.0, 40.0}) {
        State a = random_state(300, 9, true);
        NeighborList list(0.4);
        list.build(a.p.s, a.p.radius, a.cell);
        for (auto& f : a.p.force)
            f.setZero();
        a.p.u[17] = Vec3(speed, 0.0, 0.0); // |displacement| about speed * dt
        State b = a;
        const double dt = 0.02;
        const DriftPlan plan = plan_drift(a.cell, dt, 1);
        const auto test = list.displacement_test(a.p.size(), plan.h_new);
        const bool fused = test.rebuild_now || kick_and_drift(a.p, a.cell, plan, dt, true, test);
        kick_particles(b.p, b.cell.velocity_gradient(), dt, true);
        drift(b.p, b.cell, dt, 1);
        EXPECT_EQ(fused, list.needs_rebuild(b.p.s, b.cell)) << speed;
        EXPECT_EQ(fused, speed > 4.0) << speed; // 0.02 * 40 = 0.8 > 0.2; 0.08 < 0.2
    }
}

TEST(Integrator, KickWithKineticSumIsTheKickThenTheSum) {
    for (bool sheared : {false, true}) {
        State a = random_state(500, 3, sheared), b = a;
        const Mat3 L = a.cell.velocity_gradient();
        const Mat3 sum = kick_particles_and_kinetic_sum(a.p, L, 0.02, true, true);
        kick_particles(b.p, L, 0.02, true);
        const Mat3 reference = kinetic_stress_sum(b.p);
        for (std::size_t i = 0; i < a.p.size(); ++i)
            ASSERT_EQ(a.p.u[i], b.p.u[i]) << i; // the same kick kernel
        // The same products summed in the same particle order: equal up to Eigen's
        // evaluation order of m u u^T (1e-15 relative to the largest entry).
        EXPECT_LT((sum - reference).cwiseAbs().maxCoeff(), 1e-15 * reference.cwiseAbs().maxCoeff());
        EXPECT_EQ(kick_particles_and_kinetic_sum(a.p, L, 0.02, true, false), Mat3::Zero());
    }
}

TEST(Integrator, FusedPassesGiveTheSameBitsOnOneAndTwoThreads) {
    // Above kMinParallelItems the passes split the particles into one block per thread; each
    // particle's update is independent, so the bits must not depend on the thread count.
    const int saved = omp_get_max_threads();
    State base = random_state(5000, 11, true);
    NeighborList list(0.4);
    list.build(base.p.s, base.p.radius, base.cell);
    // One, two and three threads, and two threads asked for from inside a team call (the team
    // is busy, so the passes run alone): the kinetic sum is handed along the threads in
    // particle order, so it too must come out the same.
    State results[4] = {base, base, base, base};
    bool moved[4] = {false, false, false, false};
    Mat3 sums[4];
    const auto integrate = [&](int k) {
        State& st = results[k];
        const DriftPlan plan = plan_drift(st.cell, 0.02, 1);
        moved[k] = kick_and_drift(st.p, st.cell, plan, 0.02, true,
                                  list.displacement_test(st.p.size(), plan.h_new));
        sums[k] = kick_particles_and_kinetic_sum(st.p, st.cell.velocity_gradient(), 0.02, true,
                                                 true);
    };
    for (int t = 0; t < 3; ++t) {
        omp_set_num_threads(t + 1);
        integrate(t);
    }
    omp_set_num_threads(2);
    run_team(2, [&](int t, int) {
        if (t == 0)
            integrate(3);
    });
    omp_set_num_threads(saved);
    for (int k = 1; k < 4; ++k) {
        EXPECT_EQ(moved[0], moved[k]) << "run " << k;
        EXPECT_EQ(sums[0], sums[k]) << "run " << k;
    }
    for (std::size_t i = 0; i < base.p.size(); ++i)
        for (int k = 1; k < 4; ++k) {
            ASSERT_EQ(results[0].p.u[i], results[k].p.u[i]) << i << ", run " << k;
            ASSERT_EQ(results[0].p.s[i], results[k].p.s[i]) << i << ", run " << k;
            ASSERT_EQ(results[0].p.x[i], results[k].p.x[i]) << i << ", run " << k;
            ASSERT_EQ(results[0].p.omega[i], results[k].p.omega[i]) << i << ", run " << k;
        }
}

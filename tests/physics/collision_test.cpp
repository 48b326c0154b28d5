// Two-sphere collisions against the analytic linear spring-dashpot solution.
//
// Head-on: m_eff delta'' = -k_n delta - m_eff gamma_n delta', so with w0^2 = k_n/m_eff and
// w = sqrt(w0^2 - gamma_n^2/4) the contact lasts t_c = pi/w and the normal restitution is
// e_n = exp(-gamma_n t_c / 2) (no clipping of the attractive damping force, as in LAMMPS).
#include "sim/cell_driver.hpp"
#include "sim/observables.hpp"
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace flowarrest::sim;

namespace {

constexpr double kBox = 20.0;

struct Outcome {
    Vec3 u0, u1, omega0, omega1;
    double contact_time;
    double max_friction_ratio; // max |F_t| / (mu_s |F_n|) over the contact
    long sliding_steps;        // steps with the Coulomb cap active
};

// Two unit spheres (D = 1, m = 1) with centres `separation` apart along `normal`, relative
// velocity v_rel = u0 - u1 (u0 = v_rel / 2, u1 = -v_rel / 2), run until they separate.
Outcome collide(const ContactParams& contact, double dt, const Vec3& normal, const Vec3& v_rel,
                double separation = 1.05) {
    Particles p = make_polydisperse({2, 0.0, 1.0}, 1);
    const Cell cell = Cell::cube(kBox);
    const Vec3 centre(0.5, 0.5, 0.5);
    p.s[0] = centre + cell.to_scaled(0.5 * separation * normal);
    p.s[1] = centre - cell.to_scaled(0.5 * separation * normal);
    p.u[0] = 0.5 * v_rel;
    p.u[1] = -0.5 * v_rel;
    SimulationParams params;
    params.contact = contact;
    params.dt = dt;
    params.max_overlap_ratio = 0.5;
    params.sort_interval = 0; // keep the spheres' indices 0 and 1
    Simulation sim(std::move(p), cell, params,
                   std::make_unique<PrescribedDeformation>(PrescribedDeformation::none()));
    long contact_steps = 0;
    bool touched = false;
    double max_ratio = 0.0;
    long sliding_steps = 0;
    for (long step = 0; step < 100000000; ++step) {
        sim.step();
        const bool in_contact = sim.force_sums().contacts > 0;
        if (in_contact) {
            touched = true;
            ++contact_steps;
            sliding_steps += sim.force_sums().sliding;
            const Vec3 n = (sim.particles().x[0] - sim.particles().x[1]).normalized();
            const Vec3 f = sim.particles().force[0];
            const double f_n = f.dot(n);
            const Vec3 f_t = f - f_n * n;
            if (contact.mu_s > 0 && f_n != 0.0)
                max_ratio = std::max(max_ratio, f_t.norm() / (contact.mu_s * std::abs(f_n)));
        } else if (touched) {
            break;
        }
    }
    const auto& q = sim.particles();
    return {
        q.u[0],    q.u[1],       q.omega[0], q.omega[1], static_cast<double>(contact_steps) * dt,
        max_ratio, sliding_steps};
}

ContactParams damped(double gamma_n) {
    ContactParams c;
    c.k_n = 1.0;
    c.k_t = 2.0 / 7.0;
    c.gamma_n = gamma_n;
    c.gamma_t = 0.0;
    c.mu_s = 0.0;
    return c;
}

double analytic_duration(double k_n, double m_eff, double gamma_n) {
    return std::numbers::pi / std::sqrt(k_n / m_eff - 0.25 * gamma_n * gamma_n);
}

} // namespace

TEST(Collision, HeadOnRestitutionAndDurationMatchTheDampedOscillator) {
    const Vec3 normal(1, 0, 0);
    for (double gamma_n : {0.0, 0.1118, 0.5, 1.5}) {
        // dt = 1e-4 resolves the ~2.2 tau0 contact in ~22000 steps. The dashpot sees the
        // half-step velocity (first-order lag) and the end of contact is resolved to one step,
        // so both errors are O(dt): tolerances are 10 dt, relative.
        const double dt = 1e-4;
        // Approach at 0.1 d/tau0: peak overlap 0.1 / w0 = 0.07 d.
        const Outcome o = collide(damped(gamma_n), dt, normal, Vec3(-0.1, 0, 0));
        const double e_measured = (o.u0 - o.u1).dot(normal) / 0.1;
        const double t_c = analytic_duration(1.0, 0.5, gamma_n);
        const double e_expected = std::exp(-0.5 * gamma_n * t_c);
        std::printf("gamma_n %.4f: e_n %.6f (analytic %.6f), t_c %.5f (analytic %.5f)\n", gamma_n,
                    e_measured, e_expected, o.contact_time, t_c);
        EXPECT_NEAR(e_measured, e_expected, 10 * dt) << "gamma_n " << gamma_n;
        EXPECT_NEAR(o.contact_time, t_c, 10 * dt) << "gamma_n " << gamma_n;
        // Momentum is exchanged symmetrically: the centre of mass stays at rest.
        EXPECT_LT((o.u0 + o.u1).norm(), 1e-14);
    }
}

TEST(Collision, PaperTimeStepGivesRestitutionWithinOnePercent) {
    // At the PRL's dt = 0.02 (about 110 steps per contact of two mean spheres) the O(dt)
    // error of e_n stays below 1% for the default gamma_n; measured 0.018% (docs/testing.md).
    const double gamma_n = 0.1118;
    const Outcome o = collide(damped(gamma_n), 0.02, Vec3(1, 0, 0), Vec3(-0.1, 0, 0));
    const double e_expected = std::exp(-0.5 * gamma_n * analytic_duration(1.0, 0.5, gamma_n));
    std::printf("dt 0.02: e_n %.6f (analytic %.6f)\n", (o.u0.x() - o.u1.x()) / 0.1, e_expected);
    EXPECT_NEAR((o.u0.x() - o.u1.x()) / 0.1, e_expected, 0.01 * e_expected);
}

namespace {
// Oblique impacts with a stiff spring (t_c = pi / sqrt(2e6) = 2.2e-3 tau0) that start at first
// touch, so that the normal turns by only theta = v_t t_c / d ~ 2e-3 rad during the contact
// and the analytic results for a fixed normal apply. Measured deviations are in the comments.
constexpr double kStiff = 1e6;
constexpr double kStiffDt = 1e-5; // ~220 steps per contact
constexpr double kTouching = 1.0 + 1e-9;

ContactParams stiff_frictional(double mu_s) {
    ContactParams c;
    c.k_n = kStiff;
    c.k_t = 2.0 / 7.0 * kStiff;
    c.gamma_n = 0.0;
    c.gamma_t = 0.0;
    c.mu_s = mu_s;
    return c;
}

// Relative tangential velocity of the contact points, v_t + n x (R w0 + R w1).
Vec3 contact_slip(const Outcome& o, const Vec3& n) {
    const Vec3 v = o.u0 - o.u1;
    return v - v.dot(n) * n + n.cross(0.5 * o.omega0 + 0.5 * o.omega1);
}
} // namespace

TEST(Collision, ObliqueStickingImpactReversesTheContactSlip) {
    // Equal solid spheres with k_t = 2/7 k_n: the tangential spring oscillates with the normal
    // frequency (w_t^2 = 7 k_t / (2 m_eff) = w_n^2), so F_t / F_n = (2/7) v_t / v_n stays
    // constant, the contact sticks when that is below mu_s, and the slip velocity comes out
    // exactly reversed (tangential restitution -1).
    const Vec3 n(1, 0, 0);
    const Vec3 v_rel(-1.0, 0.5, 0.0); // (2/7)(0.5) = 0.143 < mu_s = 0.5
    const Outcome o = collide(stiff_frictional(0.5), kStiffDt, n, v_rel, kTouching);
    const Vec3 slip_after = contact_slip(o, n);
    // Measured -0.49961: the turn of the normal (theta ~ 1e-3) and the LAMMPS projection of
    // the spring; 5e-3 is 10x that.
    EXPECT_NEAR(slip_after.y(), -0.5, 5e-3);
    EXPECT_NEAR(slip_after.z(), 0.0, 1e-12);
    // The first step of a contact may find delta << xi (the contact began mid-step) and cap
    // once; afterwards the ratio stays at (2/7) v_t / v_n. Measured: 0 steps at the cap.
    EXPECT_LE(o.sliding_steps, 1);
    EXPECT_NEAR((o.u0 - o.u1).x(), 1.0, 1e-3); // elastic normal rebound; measured 0.99986
}

TEST(Collision, ObliqueSlidingImpactTransfersMuTimesTheNormalImpulse) {
    // Sliding throughout: the tangential impulse is mu_s times the normal impulse, and the
    // slip changes by (1/m_eff + 2 R^2/I) mu_s J_n = 7/2 mu_s J_n / m_eff for equal spheres.
    const Vec3 n(1, 0, 0);
    const Vec3 v_rel(-1.0, 1.0, 0.0);
    const double mu = 0.1;
    const Outcome o = collide(stiff_frictional(mu), kStiffDt, n, v_rel, kTouching);
    const double j_n = o.u0.x() - 0.5 * v_rel.x(); // impulse on sphere 0 along n (m = 1)
    ASSERT_GT(j_n, 0.99);
    // Spin gives the tangential impulse without the normal's leak: each sphere turns by
    // R J_t / I = 0.5 J_t / 0.1 = 5 J_t, with the same sign on both. Measured 1e-4 relative.
    EXPECT_NEAR(o.omega0.z(), o.omega1.z(), 1e-9);
    EXPECT_NEAR(o.omega0.z(), 5.0 * mu * j_n, 2e-3 * 5.0 * mu * j_n);
    // The y-impulse also carries J_n sin(theta/2) of the turning normal: measured 1.1% low.
    const double j_t = o.u0.y() - 0.5 * v_rel.y();
    EXPECT_NEAR(j_t, -mu * j_n, 0.02 * mu * j_n);
    EXPECT_NEAR(contact_slip(o, n).y(), 1.0 - 3.5 * mu * j_n / 0.5, 0.01); // measured 2e-3 off
    EXPECT_EQ(o.sliding_steps, static_cast<long>(std::lround(o.contact_time / kStiffDt)));
    EXPECT_LE(o.max_friction_ratio, 1.0 + 1e-12); // |F_t| <= mu_s |F_n| at every step
}

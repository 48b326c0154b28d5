#include "sim/contact_model.hpp"
#include "sim/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace flowarrest::sim;

namespace {

// Exact algebra in double precision: a few ulps of the largest term.
constexpr double kRoundOff = 1e-13;

ContactGeometry random_geometry(std::mt19937_64& rng) {
    auto u = [&] { return 2.0 * uniform01(rng) - 1.0; };
    ContactGeometry g;
    g.n = Vec3(u(), u(), u()).normalized();
    g.radius_i = 0.45 + 0.1 * uniform01(rng);
    g.radius_j = 0.45 + 0.1 * uniform01(rng);
    g.delta = 0.05 * uniform01(rng);
    g.r = g.radius_i + g.radius_j - g.delta;
    g.v_ij = Vec3(u(), u(), u());
    g.omega_i = Vec3(u(), u(), u());
    g.omega_j = Vec3(u(), u(), u());
    g.m_eff = 0.3 + 0.4 * uniform01(rng);
    return g;
}

ContactParams frictional(double mu_s) {
    ContactParams p;
    p.k_n = 1.0;
    p.k_t = 2.0 / 7.0;
    p.gamma_n = 0.5;
    p.gamma_t = 0.25;
    p.mu_s = mu_s;
    return p;
}

} // namespace

TEST(ContactModel, NormalForceIsHookeanSpringDashpot) {
    ContactParams p = frictional(0.0);
    ContactGeometry g;
    g.n = Vec3(0, 0, 1);
    g.delta = 0.01;
    g.r = 0.99;
    g.v_ij = Vec3(0.3, 0.0, -0.2); // approaching: v.n < 0
    g.m_eff = 0.5;
    const Vec3 f = normal_contact_force(p, g);
    const double expected = p.k_n * g.delta - g.m_eff * p.gamma_n * (-0.2);
    EXPECT_NEAR(f.z(), expected, kRoundOff);
    EXPECT_EQ(f.x(), 0.0);
    EXPECT_EQ(f.y(), 0.0);
}

TEST(ContactModel, CoulombCapHoldsForRandomContactsAndSpringHistories) {
    std::mt19937_64 rng(7);
    for (double mu : {1e-3, 0.065, 0.5, 1.0, 3.0}) {
        const ContactParams p = frictional(mu);
        for (int k = 0; k < 2000; ++k) {
            const ContactGeometry g = random_geometry(rng);
            TangentialSpring spring;
            spring.xi =
                0.2 * Vec3(uniform01(rng) - 0.5, uniform01(rng) - 0.5, uniform01(rng) - 0.5);
            const ContactForce c = contact_force(p, g, spring, 0.02);
            const double f_n = c.force.dot(g.n);
            const Vec3 f_t = c.force - f_n * g.n;
            EXPECT_LE(f_t.norm(), mu * std::abs(f_n) * (1.0 + kRoundOff) + kRoundOff);
            // The spring lies in the tangent plane after every update.
            EXPECT_NEAR(spring.xi.dot(g.n), 0.0, kRoundOff);
            // At the cap, the stored spring reproduces the capped force: F_t = -k_t xi - m g_t
            // v_tr.
            if (c.sliding) {
                const double v_n = g.v_ij.dot(g.n);
                const Vec3 v_tr =
                    g.v_ij - v_n * g.n + g.n.cross(c.arm_i * g.omega_i + c.arm_j * g.omega_j);
                const Vec3 f_from_spring = -p.k_t * spring.xi - g.m_eff * p.gamma_t * v_tr;
                EXPECT_LT((f_from_spring - f_t).norm(), 1e-12);
            }
        }
    }
}

TEST(ContactModel, ForceOnJIsMinusForceOnI) {
    std::mt19937_64 rng(11);
    const ContactParams p = frictional(0.5);
    for (int k = 0; k < 500; ++k) {
        const ContactGeometry g = random_geometry(rng);
        TangentialSpring s_ij;
        s_ij.xi = 0.05 * g.n.unitOrthogonal();
        // The same contact seen from j: normal, velocity and spring reversed, roles swapped.
        ContactGeometry h = g;
        h.n = -g.n;
        h.v_ij = -g.v_ij;
        std::swap(h.omega_i, h.omega_j);
        std::swap(h.radius_i, h.radius_j);
        TangentialSpring s_ji;
        s_ji.xi = -s_ij.xi;
        const ContactForce a = contact_force(p, g, s_ij, 0.02);
        const ContactForce b = contact_force(p, h, s_ji, 0.02);
        EXPECT_LT((a.force + b.force).norm(), kRoundOff);
        EXPECT_LT((s_ij.xi + s_ji.xi).norm(), kRoundOff);
        // Torques -arm n x F_t agree on both sides (both use the same n x F_t).
        EXPECT_LT((a.arm_i * a.n_cross_ft - b.arm_j * b.n_cross_ft).norm(), kRoundOff);
    }
}

TEST(ContactModel, ZeroFrictionGivesThePureNormalForce) {
    std::mt19937_64 rng(3);
    const ContactParams p = frictional(0.0);
    for (int k = 0; k < 100; ++k) {
        const ContactGeometry g = random_geometry(rng);
        TangentialSpring spring;
        const ContactForce c = contact_force(p, g, spring, 0.02);
        EXPECT_LT((c.force - normal_contact_force(p, g)).norm(), kRoundOff);
    }
}

TEST(ContactModel, SpringIsProjectedWhenTheNormalRotates) {
    // A spring along x with the normal tilted by theta: after the update it lies in the new
    // tangent plane and its length is cos(theta) of the old one (LAMMPS projection).
    ContactParams p = frictional(10.0);
    p.gamma_t = 0.0;
    ContactGeometry g;
    const double theta = 0.1;
    g.n = Vec3(std::sin(theta), 0.0, std::cos(theta));
    g.delta = 0.01;
    g.r = 0.99;
    g.v_ij = Vec3::Zero();
    g.omega_i = g.omega_j = Vec3::Zero();
    g.radius_i = g.radius_j = 0.5;
    g.m_eff = 0.5;
    TangentialSpring spring;
    spring.xi = Vec3(0.01, 0.0, 0.0);
    contact_force(p, g, spring, 0.02);
    EXPECT_NEAR(spring.xi.dot(g.n), 0.0, kRoundOff);
    EXPECT_NEAR(spring.xi.norm(), 0.01 * std::cos(theta), kRoundOff);
}

TEST(ContactModel, TorqueArmAtContactPointIsRadiusMinusHalfOverlap) {
    EXPECT_EQ(torque_arm_length(TorqueArm::radius, 0.5, 0.02), 0.5);
    EXPECT_DOUBLE_EQ(torque_arm_length(TorqueArm::contact_point, 0.5, 0.02), 0.49);
}

TEST(ContactModel, ValidateNamesEveryBadParameter) {
    ContactParams p;
    p.k_n = -1.0;
    p.gamma_n = -0.1;
    p.gamma_t = std::nan("");
    p.mu_s = -0.5;
    const auto problems = p.validate();
    ASSERT_EQ(problems.size(), 4u);
    EXPECT_NE(problems[0].find("k_n"), std::string::npos);
    EXPECT_NE(problems[0].find("-1"), std::string::npos);
    EXPECT_NE(problems[1].find("gamma_n"), std::string::npos);
    EXPECT_NE(problems[2].find("gamma_t"), std::string::npos);
    EXPECT_NE(problems[3].find("mu_s"), std::string::npos);
    ContactParams no_spring;
    no_spring.k_t = 0.0;
    no_spring.mu_s = 0.5;
    EXPECT_EQ(no_spring.validate().size(), 1u);
    EXPECT_TRUE(ContactParams{}.validate().empty());
}

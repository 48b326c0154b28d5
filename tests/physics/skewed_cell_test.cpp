// Forces, stress and contacts in strongly skewed cells and through lattice reductions.
#include "sim/cell_driver.hpp"
#include "sim/observables.hpp"
#include "sim/simulation.hpp"

#include "support/reference_forces.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

using namespace flowarrest::sim;
using flowarrest::testing::reference_forces;

namespace {

std::unique_ptr<CellDriver> shear(double rate) {
    return std::make_unique<PrescribedDeformation>(PrescribedDeformation::simple_shear_xy(rate));
}

// Contacts (delta > 0) among the listed pairs of a simulation.
std::set<std::pair<int, int>> contacts_of(const Simulation& sim) {
    std::set<std::pair<int, int>> out;
    const auto& pairs = sim.pairs();
    const auto& p = sim.particles();
    const ImageShifts shifts(sim.cell().h());
    for (std::size_t i = 0; i < p.size(); ++i)
        for (auto q = pairs.row_start[i]; q < pairs.row_start[i + 1]; ++q) {
            const auto k = static_cast<std::size_t>(q);
            const auto j = static_cast<std::size_t>(pairs.j[k]);
            const Vec3 r = p.x[i] - p.x[j] - shifts.shift[pairs.image[k]];
            if (r.norm() < p.radius[i] + p.radius[j])
                out.insert({static_cast<int>(i), static_cast<int>(j)});
        }
    return out;
}

// Round-off of sums of O(10) terms of size `scale`, with positions of size ~ 10 d.
constexpr double kRelRoundOff = 1e-10;

} // namespace

TEST(SkewedCell, ForcesTorquesAndStressMatchAllImagesBruteForceFarBeyondHalfTilt) {
    SimulationParams params;
    params.contact.mu_s = 0.5;
    auto dense = flowarrest::testing::make_dense(150, 0.60, 41, params, 2000);
    Particles p = dense->particles();
    // Give every particle a velocity and a spin so that every term of the force is exercised.
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double a = static_cast<double>(i);
        p.u[i] = 0.01 * Vec3(std::sin(a), std::cos(3.0 * a), std::sin(7.0 * a));
        p.omega[i] = 0.02 * Vec3(std::cos(a), std::sin(2.0 * a), std::cos(5.0 * a));
    }
    // Describe the same lattice with a cell skewed far beyond +-1/2: h' = h M^-1, s' = M s.
    Mat3i M = Mat3i::Identity();
    M(0, 1) = 3;
    M(0, 2) = -2;
    M(1, 2) = 2;
    const Mat3 h_skewed = dense->cell().h() * M.cast<double>().inverse();
    Mat3 L = Mat3::Zero();
    L(0, 1) = 2e-3;
    L(1, 2) = -1e-3;
    const Cell skewed(h_skewed, L);
    for (auto& s : p.s) s = M.cast<double>() * s;
    ASSERT_GT(std::abs(skewed.h()(0, 1)), 2.0 * skewed.h()(0, 0));

    const auto ref = reference_forces(params.contact, skewed, p, params.dt, 7);
    ASSERT_GT(ref.contacts.size(), 100u);

    auto driver = std::make_unique<PrescribedDeformation>(L);
    Simulation sim(p, skewed, params, std::move(driver)); // reduces the cell internally
    EXPECT_GE(sim.lattice_reductions(), 1);
    EXPECT_EQ(contacts_of(sim), ref.contacts);
    double force_scale = 0.0;
    for (const auto& f : ref.force) force_scale = std::max(force_scale, f.norm());
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_LT((sim.particles().force[i] - ref.force[i]).norm(), kRelRoundOff * force_scale);
        EXPECT_LT((sim.particles().torque[i] - ref.torque[i]).norm(), kRelRoundOff * force_scale);
    }
    EXPECT_LT((sim.force_sums().virial - ref.virial).norm(), kRelRoundOff * ref.virial.norm());
}

TEST(SkewedCell, LatticeReductionChangesNoForceStressOrHistory) {
    SimulationParams params;
    params.contact.mu_s = 0.5;
    auto run_to_tilt = [&]() {
        auto sim = flowarrest::testing::make_dense(200, 0.62, 42, params, 2000);
        sim->set_driver(shear(0.05));
        // Shear until the tilt is just below the flip threshold, with history built up.
        while (sim->cell().h()(0, 1) < 0.55 * sim->cell().h()(0, 0)) sim->step();
        return sim;
    };
    auto flipped = run_to_tilt();
    auto kept = run_to_tilt();
    const long reductions = flipped->lattice_reductions();
    flipped->rebuild(true);
    kept->rebuild(false);
    ASSERT_EQ(flipped->lattice_reductions(), reductions + 1);
    ASSERT_LT(flipped->cell().h()(0, 1), 0.0); // the tilt went from +0.55 Lx to -0.45 Lx

    const auto& a = flipped->particles();
    const auto& b = kept->particles();
    double scale = 0.0;
    for (const auto& f : b.force) scale = std::max(scale, f.norm());
    ASSERT_GT(scale, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_LT((a.force[i] - b.force[i]).norm(), kRelRoundOff * scale);
        EXPECT_LT((a.torque[i] - b.torque[i]).norm(), kRelRoundOff * scale);
    }
    EXPECT_LT((flipped->stress() - kept->stress()).norm(), kRelRoundOff * kept->stress().norm());

    // Every spring of a contact is carried, keyed by its pair.
    std::map<std::pair<int, int>, Vec3> springs_kept;
    const auto& pk = kept->pairs();
    long nonzero = 0;
    for (std::size_t i = 0; i + 1 < pk.row_start.size(); ++i)
        for (auto q = pk.row_start[i]; q < pk.row_start[i + 1]; ++q) {
            const Vec3& xi = kept->springs()[static_cast<std::size_t>(q)].xi;
            springs_kept[{static_cast<int>(i), pk.j[static_cast<std::size_t>(q)]}] = xi;
            nonzero += xi.squaredNorm() > 0.0;
        }
    ASSERT_GT(nonzero, 50);
    const auto& pf = flipped->pairs();
    for (std::size_t i = 0; i + 1 < pf.row_start.size(); ++i)
        for (auto q = pf.row_start[i]; q < pf.row_start[i + 1]; ++q) {
            const Vec3& xi = flipped->springs()[static_cast<std::size_t>(q)].xi;
            if (xi.squaredNorm() == 0.0) continue;
            const auto it = springs_kept.find({static_cast<int>(i), pf.j[static_cast<std::size_t>(q)]});
            ASSERT_NE(it, springs_kept.end());
            EXPECT_LT((it->second - xi).norm(), kRelRoundOff * xi.norm() + 1e-15);
        }
}

TEST(SkewedCell, ContactSetMatchesBruteForceThroughStrainBeyondFifty) {
    SimulationParams params;
    params.contact.mu_s = 0.3;
    params.contact.gamma_n = 0.5;
    params.contact.gamma_t = 0.25;
    auto sim = flowarrest::testing::make_dense(150, 0.60, 43, params, 2000);
    const double rate = 0.02; // inertial number ~ 0.02 sqrt(rho/p): dense flow, overlaps < 0.1 d
    sim->set_driver(shear(rate));
    const long total_steps = std::lround(52.0 / (rate * params.dt));
    const long check_every = 4000;
    long checks = 0;
    for (long k = 1; k <= total_steps; ++k) {
        sim->step();
        if (k % check_every != 0) continue;
        const auto ref = reference_forces(params.contact, sim->cell(), sim->particles(), params.dt, 1);
        ASSERT_EQ(contacts_of(*sim), ref.contacts) << "step " << k;
        ASSERT_EQ(static_cast<std::size_t>(sim->force_sums().contacts), ref.contacts.size());
        ++checks;
    }
    EXPECT_GE(checks, 25);
    EXPECT_GT(sim->lattice_reductions(), 40); // a flip per unit strain
    EXPECT_GT(sim->neighbor_rebuilds(), 100);
}

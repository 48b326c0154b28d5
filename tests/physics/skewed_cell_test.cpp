// Forces, stress and contacts in strongly skewed cells and through lattice reductions.
#include "support/reference_forces.hpp"
#include "support/scenes.hpp"

#include "sim/cell_driver.hpp"
#include "sim/observables.hpp"
#include "sim/simulation.hpp"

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

// Contacts (delta > 0) among the listed pairs of a simulation, by the simulation's internal
// indices, or by the input indices (ids) when by_id is set.
std::set<std::pair<int, int>> contacts_of(const Simulation& sim, bool by_id = false) {
    std::set<std::pair<int, int>> out;
    const auto& pairs = sim.pairs();
    const auto& p = sim.particles();
    const ImageShifts shifts(sim.cell().h());
    for (std::size_t i = 0; i < p.size(); ++i)
        for (auto q = pairs.row_start[i]; q < pairs.row_start[i + 1]; ++q) {
            const auto k = static_cast<std::size_t>(q);
            const auto j = static_cast<std::size_t>(pairs.j[k]);
            const Vec3 r = p.x[i] - p.x[j] - shifts.shift[pairs.image[k]];
            if (r.norm() >= p.radius[i] + p.radius[j])
                continue;
            int a = static_cast<int>(i), b = static_cast<int>(j);
            if (by_id) {
                a = sim.ids()[i];
                b = sim.ids()[j];
            }
            out.insert({std::min(a, b), std::max(a, b)});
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
    for (auto& s : p.s)
        s = M.cast<double>() * s;
    ASSERT_GT(std::abs(skewed.h()(0, 1)), 2.0 * skewed.h()(0, 0));

    const auto ref = reference_forces(params.contact, skewed, p, params.dt, 7);
    ASSERT_GT(ref.contacts.size(), 100u);

    auto driver = std::make_unique<PrescribedDeformation>(L);
    Simulation sim(p, skewed, params, std::move(driver)); // reduces the cell internally
    EXPECT_GE(sim.lattice_reductions(), 1);
    EXPECT_EQ(contacts_of(sim, true), ref.contacts);
    double force_scale = 0.0;
    for (const auto& f : ref.force)
        force_scale = std::max(force_scale, f.norm());
    for (std::size_t k = 0; k < p.size(); ++k) {
        const auto i = static_cast<std::size_t>(sim.ids()[k]); // the simulation sorts particles
        EXPECT_LT((sim.particles().force[k] - ref.force[i]).norm(), kRelRoundOff * force_scale);
        EXPECT_LT((sim.particles().torque[k] - ref.torque[i]).norm(), kRelRoundOff * force_scale);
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
        while (sim->cell().h()(0, 1) < 0.55 * sim->cell().h()(0, 0))
            sim->step();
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
    // The rebuild may re-sort the particles, differently in the two cells: match by id.
    std::vector<std::size_t> b_index_of_id(b.size());
    for (std::size_t k = 0; k < b.size(); ++k)
        b_index_of_id[static_cast<std::size_t>(kept->ids()[k])] = k;
    double scale = 0.0;
    for (const auto& f : b.force)
        scale = std::max(scale, f.norm());
    ASSERT_GT(scale, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        const std::size_t k = b_index_of_id[static_cast<std::size_t>(flipped->ids()[i])];
        EXPECT_LT((a.force[i] - b.force[k]).norm(), kRelRoundOff * scale);
        EXPECT_LT((a.torque[i] - b.torque[k]).norm(), kRelRoundOff * scale);
    }
    EXPECT_LT((flipped->stress() - kept->stress()).norm(), kRelRoundOff * kept->stress().norm());

    // Every spring of a contact is carried, keyed by its pair of ids (the spring of (j, i)
    // is minus that of (i, j)).
    auto springs_by_id = [](const Simulation& sim) {
        std::map<std::pair<int, int>, Vec3> out;
        const auto& pairs = sim.pairs();
        for (std::size_t i = 0; i + 1 < pairs.row_start.size(); ++i)
            for (auto q = pairs.row_start[i]; q < pairs.row_start[i + 1]; ++q) {
                const Vec3& xi = sim.springs()[static_cast<std::size_t>(q)].xi;
                if (xi.squaredNorm() == 0.0)
                    continue;
                const int id_i = sim.ids()[i];
                const int id_j =
                    sim.ids()[static_cast<std::size_t>(pairs.j[static_cast<std::size_t>(q)])];
                out[{std::min(id_i, id_j), std::max(id_i, id_j)}] = id_i < id_j ? xi : Vec3(-xi);
            }
        return out;
    };
    const auto springs_kept = springs_by_id(*kept);
    const auto springs_flipped = springs_by_id(*flipped);
    ASSERT_GT(springs_kept.size(), 50u);
    ASSERT_EQ(springs_kept.size(), springs_flipped.size());
    for (const auto& [pair, xi] : springs_flipped) {
        const auto it = springs_kept.find(pair);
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
        if (k % check_every != 0)
            continue;
        const auto ref =
            reference_forces(params.contact, sim->cell(), sim->particles(), params.dt, 1);
        ASSERT_EQ(contacts_of(*sim), ref.contacts) << "step " << k;
        ASSERT_EQ(static_cast<std::size_t>(sim->force_sums().contacts), ref.contacts.size());
        ++checks;
    }
    EXPECT_GE(checks, 25);
    EXPECT_GT(sim->lattice_reductions(), 40); // a flip per unit strain
    EXPECT_GT(sim->neighbor_rebuilds(), 100);
}

TEST(SkewedCell, SpatialSortingChangesNoForceAndCarriesEverySpring) {
    // The same sheared frictional run with the particle arrays re-sorted every 50 steps and
    // never: matched by id, forces and springs agree to round-off amplified over 400 steps.
    SimulationParams params;
    params.contact.mu_s = 0.5;
    auto make = [&](long sort_interval) {
        SimulationParams p = params;
        p.sort_interval = sort_interval;
        auto sim = flowarrest::testing::make_dense(1200, 0.61, 44, p, 1500);
        sim->set_driver(shear(0.02));
        sim->run(400);
        return sim;
    };
    const auto sorted = make(50);
    const auto unsorted = make(0);
    std::vector<std::size_t> k_of_id(unsorted->particles().size());
    for (std::size_t k = 0; k < k_of_id.size(); ++k) {
        ASSERT_EQ(unsorted->ids()[k], static_cast<int>(k)); // never sorted
        k_of_id[static_cast<std::size_t>(sorted->ids()[k])] = k;
    }
    long moved = 0;
    double scale = 0.0;
    for (const auto& f : unsorted->particles().force)
        scale = std::max(scale, f.norm());
    for (std::size_t i = 0; i < k_of_id.size(); ++i) {
        const std::size_t k = k_of_id[i];
        moved += k != i;
        // Summation order differs between the orders, and a dense flow amplifies it by
        // e^(lambda t) over t = 8 tau0; 1e-6 of the largest force is far above that and far
        // below any physical difference (a lost spring changes a force by ~ 10%).
        EXPECT_LT((sorted->particles().force[k] - unsorted->particles().force[i]).norm(),
                  1e-6 * scale);
    }
    EXPECT_GT(moved, 1000);
    EXPECT_EQ(sorted->force_sums().contacts, unsorted->force_sums().contacts);
    EXPECT_EQ(sorted->force_sums().sliding, unsorted->force_sums().sliding);
}

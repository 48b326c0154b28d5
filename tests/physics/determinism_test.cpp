// A seed gives a bit-identical run, for any number of threads.
#include "support/scenes.hpp"

#include "sim/arrest_run.hpp"
#include "sim/cell_driver.hpp"
#include "sim/simulation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

using namespace flowarrest::sim;

namespace {

struct Snapshot {
    std::vector<Vec3> s, u, omega, force, torque;
    std::vector<Vec3> springs;
    Mat3 h, virial;
    double potential_energy = 0;
};

Snapshot run_sheared(std::uint64_t seed, int threads, ForceKernel kernel = ForceKernel::compact,
                     double mu_s = 0.5, bool potential_energy = true,
                     double inner_skin = SimulationParams{}.inner_skin,
                     long* inner_filters = nullptr) {
    omp_set_num_threads(threads);
    SimulationParams params;
    params.contact.mu_s = mu_s;
    params.inner_skin = inner_skin;
    // Above kMinParallelItems, so that every loop really runs on `threads` threads.
    auto sim = flowarrest::testing::make_dense(1500, 0.61, seed, params, 1500);
    sim->set_force_kernel(kernel);
    sim->set_potential_energy(potential_energy);
    sim->set_driver(
        std::make_unique<PrescribedDeformation>(PrescribedDeformation::simple_shear_xy(0.02)));
    sim->run(1000);
    Snapshot out{sim->particles().s,
                 sim->particles().u,
                 sim->particles().omega,
                 sim->particles().force,
                 sim->particles().torque,
                 {},
                 sim->cell().h(),
                 sim->force_sums().virial,
                 sim->force_sums().potential_energy};
    // Springs by listed pair, so that runs with and without the inner list compare.
    const SimulationState state = sim->state();
    for (const auto& sp : state.springs)
        out.springs.push_back(sp.xi);
    if (inner_filters)
        *inner_filters = sim->inner_filters();
    omp_set_num_threads(omp_get_num_procs());
    return out;
}

bool bit_identical(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_identical(const Snapshot& a, const Snapshot& b) {
    EXPECT_TRUE(bit_identical(a.s, b.s));
    EXPECT_TRUE(bit_identical(a.u, b.u));
    EXPECT_TRUE(bit_identical(a.omega, b.omega));
    EXPECT_TRUE(bit_identical(a.force, b.force));
    EXPECT_TRUE(bit_identical(a.torque, b.torque));
    EXPECT_TRUE(bit_identical(a.springs, b.springs));
    EXPECT_EQ(std::memcmp(a.h.data(), b.h.data(), sizeof(Mat3)), 0);
    EXPECT_EQ(std::memcmp(a.virial.data(), b.virial.data(), sizeof(Mat3)), 0);
}

} // namespace

TEST(Determinism, SameSeedGivesABitIdenticalRun) {
    const Snapshot a = run_sheared(51, 2);
    const Snapshot b = run_sheared(51, 2);
    expect_identical(a, b);
    const Snapshot c = run_sheared(52, 2);
    EXPECT_FALSE(bit_identical(a.s, c.s)); // and another seed gives another run
}

TEST(Determinism, ThreadCountDoesNotChangeASingleBit) {
    const Snapshot one = run_sheared(53, 1);
    const Snapshot two = run_sheared(53, 2);
    const Snapshot three = run_sheared(53, 3);
    expect_identical(one, two);
    expect_identical(one, three);
}

// The compacting kernel keeps the reference kernel's order of every sum, so over 1000 steps
// of a sheared dense packing (forces, torques, springs, the virial behind the stress) the two
// agree bit for bit, with friction and without, on one thread (scatter) and two (gather).
// Bitwise is stronger than the 1e-12: one differing rounding would fail it.
TEST(Determinism, CompactKernelGivesTheReferenceKernelsBits) {
    for (const double mu_s : {0.5, 0.0}) {
        for (const int threads : {1, 2}) {
            SCOPED_TRACE("mu_s " + std::to_string(mu_s) + ", threads " + std::to_string(threads));
            const Snapshot reference = run_sheared(54, threads, ForceKernel::reference, mu_s);
            const Snapshot compact = run_sheared(54, threads, ForceKernel::compact, mu_s);
            expect_identical(reference, compact);
            EXPECT_GT(reference.virial.norm(), 0.0);
        }
    }
}

// Issue 11: the inner list (forces over the listed pairs within R_i + R_j + inner_skin,
// refiltered as they move) changes no bit: every contact is in it, in the full list's order.
// Sheared dense packing, friction on and off, both kernels' paths on one and two threads.
TEST(Determinism, InnerListGivesTheFullListsBits) {
    for (const double mu_s : {0.5, 0.0}) {
        for (const int threads : {1, 2}) {
            for (const ForceKernel kernel : {ForceKernel::compact, ForceKernel::reference}) {
                SCOPED_TRACE("mu_s " + std::to_string(mu_s) + ", threads " +
                             std::to_string(threads) + ", kernel " +
                             (kernel == ForceKernel::compact ? "compact" : "reference"));
                const Snapshot full = run_sheared(56, threads, kernel, mu_s, true, 0.0);
                long filters = 0;
                const Snapshot inner = run_sheared(56, threads, kernel, mu_s, true, 0.02, &filters);
                expect_identical(full, inner);
                EXPECT_GT(filters, 5); // refiltered between rebuilds, not only at them
            }
        }
    }
}

// The default (mixed) cell from the dilute start: L has volume and shear entries in one row,
// where the affine term's order of operations matters (Eigen's product fused it on FMA
// targets and the compact kernel did not: this test caught it, the sheared one above could
// not, with one entry of L). Every particle state and spring, bit for bit, after 10000 steps.
TEST(Determinism, CompactKernelGivesTheReferenceKernelsBitsInTheDefaultCell) {
    struct End {
        Particles particles;
        long steps, contacts;
    };
    auto run_with = [](ForceKernel kernel, double inner_skin = SimulationParams{}.inner_skin) {
        RunConfig c;
        c.n = 300;
        c.sim.inner_skin = inner_skin;
        c.sim.contact.mu_s = 1.0;
        c.tau_a = 2e-5;
        c.t_max = 200.0;
        c.seed = 3;
        ArrestRun run(c);
        run.set_force_kernel(kernel);
        run.advance();
        return End{run.simulation().particles(), run.simulation().step_count(),
                   run.simulation().force_sums().contacts};
    };
    omp_set_num_threads(1);
    const End reference = run_with(ForceKernel::reference);
    const End compact = run_with(ForceKernel::compact);
    // One list against the default inner one, through the collapse (fast refilterings).
    const End one_list = run_with(ForceKernel::compact, 0.0);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_TRUE(bit_identical(reference.particles.u, one_list.particles.u));
    EXPECT_TRUE(bit_identical(reference.particles.s, one_list.particles.s));
    EXPECT_TRUE(bit_identical(reference.particles.omega, one_list.particles.omega));
    ASSERT_EQ(reference.steps, 10000);
    EXPECT_TRUE(bit_identical(reference.particles.u, compact.particles.u));
    EXPECT_TRUE(bit_identical(reference.particles.omega, compact.particles.omega));
    EXPECT_TRUE(bit_identical(reference.particles.torque, compact.particles.torque));
    EXPECT_TRUE(bit_identical(reference.particles.s, compact.particles.s));
    EXPECT_GT(reference.contacts, 0);
}

// Issue 11: a run sums the contacts' energy only when asked (ArrestRun never is); leaving it
// out changes no other bit, on one thread and on two.
TEST(Determinism, LeavingOutThePotentialEnergyChangesNoOtherBit) {
    for (const int threads : {1, 2}) {
        SCOPED_TRACE("threads " + std::to_string(threads));
        const Snapshot on = run_sheared(55, threads, ForceKernel::compact, 0.5, true);
        const Snapshot off = run_sheared(55, threads, ForceKernel::compact, 0.5, false);
        expect_identical(on, off);
        EXPECT_GT(on.potential_energy, 0.0);
        EXPECT_EQ(off.potential_energy, 0.0);
    }
}

// The several-thread split moves with the threads' busy times (ForceScratch::balance_by_time),
// so a run's split is not reproducible: its bits must not depend on it. One force call on a
// sheared dense packing (friction: springs advanced too), on 2 and 3 threads with fixed splits
// from very unequal to equal, against one thread: forces, torques, springs and the virial,
// bit for bit.
TEST(Determinism, TheForceSplitDoesNotChangeASingleBit) {
    SimulationParams params;
    params.contact.mu_s = 0.5;
    auto sim = flowarrest::testing::make_dense(1500, 0.61, 58, params, 1500);
    sim->set_driver(
        std::make_unique<PrescribedDeformation>(PrescribedDeformation::simple_shear_xy(0.02)));
    sim->run(300); // springs loaded
    struct Result {
        Particles particles;
        std::vector<TangentialSpring> springs;
        ForceSums sums;
    };
    const auto call = [&](int threads, std::vector<double> bounds) {
        omp_set_num_threads(threads);
        Result r{sim->particles(), sim->springs(), {}};
        ForceScratch scratch;
        scratch.balance_by_time = false;
        scratch.split_bounds = std::move(bounds);
        r.sums = compute_forces(sim->params().contact, sim->cell(), sim->pairs(), r.springs,
                                sim->params().dt, sim->params().drag, r.particles, scratch);
        omp_set_num_threads(omp_get_num_procs());
        return r;
    };
    const Result one = call(1, {});
    ASSERT_GT(one.sums.contacts, 1000);
    const std::vector<std::vector<double>> splits = {
        {0.0, 0.05, 1.0}, {0.0, 0.5, 1.0}, {0.0, 0.95, 1.0}, {0.0, 0.1, 0.2, 1.0},
        {0.0, 0.6, 0.9, 1.0}, {}};
    for (const auto& bounds : splits) {
        const int threads = bounds.empty() ? 2 : static_cast<int>(bounds.size()) - 1;
        SCOPED_TRACE("threads " + std::to_string(threads) + ", split " +
                     (bounds.size() > 1 ? std::to_string(bounds[1]) : std::string("equal")));
        const Result many = call(threads, bounds);
        EXPECT_TRUE(bit_identical(one.particles.force, many.particles.force));
        EXPECT_TRUE(bit_identical(one.particles.torque, many.particles.torque));
        ASSERT_EQ(one.springs.size(), many.springs.size());
        EXPECT_EQ(std::memcmp(one.springs.data(), many.springs.data(),
                              one.springs.size() * sizeof(TangentialSpring)),
                  0);
        EXPECT_EQ(std::memcmp(one.sums.virial.data(), many.sums.virial.data(), sizeof(Mat3)), 0);
        EXPECT_EQ(one.sums.contacts, many.sums.contacts);
    }
}

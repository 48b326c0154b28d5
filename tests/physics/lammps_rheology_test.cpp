// The steady-shear stresses of the standard scene against LAMMPS (another DEM code, same
// contact model, time step and preparation protocol; reference values in
// tests/data/lammps_rheology.tsv, made by bench/rheology_vs_lammps.sh, docs/core.md).
#include "bench/standard_scene.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace flowarrest::sim;

namespace {

struct Estimate {
    double mean = 0, se = 0;
    double sd = 0; // LAMMPS only: the spread of one run about the mean (other packings)
};

struct Rheology {
    Estimate p, shear, mu, z;
};

// Mean of each quantity over samples[from, end), with the standard error of 10 block means
// (samples are correlated over a strain of ~0.1; blocks of 0.25 are nearly independent).
Rheology block_average(const std::vector<std::array<double, 3>>& rows) {
    constexpr std::size_t blocks = 10;
    const std::size_t size = rows.size() / blocks;
    // per block: p, shear stress, Z, and the block's mu
    std::array<std::array<double, 4>, blocks> means{};
    for (std::size_t b = 0; b < blocks; ++b) {
        for (std::size_t k = 0; k < size; ++k)
            for (std::size_t q = 0; q < 3; ++q)
                means[b][q] += rows[b * size + k][q] / static_cast<double>(size);
        means[b][3] = means[b][1] / means[b][0];
    }
    std::array<Estimate, 4> e;
    for (std::size_t q = 0; q < 4; ++q) {
        double sum = 0, sum2 = 0;
        for (const auto& m : means)
            sum += m[q];
        const double mean = sum / blocks;
        for (const auto& m : means)
            sum2 += (m[q] - mean) * (m[q] - mean);
        e[q] = {mean, std::sqrt(sum2 / (blocks - 1) / blocks)};
    }
    e[3].mean = e[1].mean / e[0].mean; // mu of the whole window; its error from the blocks
    return {e[0], e[1], e[3], e[2]};
}

// The LAMMPS row for (N, mu_s, erate): p, shear stress, mu and Z, each the mean over runs on
// independent packings with its standard error and the run-to-run standard deviation.
Rheology lammps_reference(long n, double mu_s, double erate) {
    std::ifstream in(std::string(FLOWARREST_TEST_DATA_DIR) + "/lammps_rheology.tsv");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("N\t", 0) == 0)
            continue;
        std::istringstream row(line);
        long rn, runs;
        double rmu, rrate, from, to;
        Rheology r;
        row >> rn >> rmu >> rrate >> from >> to >> runs;
        for (Estimate* e : {&r.p, &r.shear, &r.mu, &r.z})
            row >> e->mean >> e->se >> e->sd;
        if (rn == n && rmu == mu_s && rrate == erate)
            return r;
    }
    ADD_FAILURE() << "no LAMMPS row for N " << n << ", mu_s " << mu_s << ", erate " << erate;
    return {};
}

void expect_agreement(const char* name, const Estimate& ours, const Estimate& lammps) {
    // One run of ours on its own packing against LAMMPS' mean over its packings: their
    // difference has the variance of one run about the mean (LAMMPS' run-to-run spread, which
    // holds its runs' own noise), of LAMMPS' mean, and of our shorter run's noise. 3 of it is
    // a 0.3% false alarm for Gaussian errors.
    const double sigma =
        std::sqrt(lammps.sd * lammps.sd + lammps.se * lammps.se + ours.se * ours.se);
    std::printf("%s: flowarrest %.5g +- %.2g, LAMMPS %.5g +- %.2g (one run +- %.2g), z %+.2f\n",
                name, ours.mean, ours.se, lammps.mean, lammps.se, lammps.sd,
                (ours.mean - lammps.mean) / sigma);
    EXPECT_NEAR(ours.mean, lammps.mean, 3.0 * sigma) << name;
}

void compare_with_lammps(long n, double mu_s, double erate, double strain_to) {
    const Rheology lammps = lammps_reference(n, mu_s, erate);
    const double skip = 0.5; // the start-up of the shear flow, left out as in the reference
    std::unique_ptr<Simulation> sim =
        flowarrest::bench::prepare_standard_scene(n, mu_s, 1, ForceKernel::compact, erate);
    const double dt = sim->params().dt;
    const long sample = std::lround(0.01 / (erate * dt));
    std::vector<std::array<double, 3>> rows;
    for (long done = 0; erate * dt * static_cast<double>(done) < strain_to - 1e-9;) {
        sim->run(sample);
        done += sample;
        if (erate * dt * static_cast<double>(done) < skip)
            continue;
        const flowarrest::bench::ContactStressSample c =
            flowarrest::bench::sample_contact_stress(*sim);
        rows.push_back({c.p, c.shear, c.z});
    }
    const Rheology ours = block_average(rows);
    expect_agreement("p", ours.p, lammps.p);
    expect_agreement("shear stress", ours.shear, lammps.shear);
    expect_agreement("mu", ours.mu, lammps.mu);
    expect_agreement("Z", ours.z, lammps.z);
}

} // namespace

TEST(LammpsRheology, FrictionalSteadyShearStressesAgree) {
    // N = 1000, mu_s = 0.5, rate 1e-3, strain 0.5 to 3 here (LAMMPS: 0.5 to 5, 4 packings).
    compare_with_lammps(1000, 0.5, 1e-3, 3.0);
}

TEST(LammpsRheology, NearlyFrictionlessSteadyShearStressesAgree) {
    // mu_s = 0.001: below jamming at phi 0.6, a collisional flow (Z ~ 1.6).
    compare_with_lammps(1000, 0.001, 1e-3, 3.0);
}

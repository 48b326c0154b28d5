// shear_rheology: the stresses of the standard scene (bench/standard_scene.hpp) under simple
// shear at fixed volume, for a side-by-side with LAMMPS on the same scene
// (bench/lammps/in.rheology, bench/rheology_vs_lammps.sh). Prints one TSV row every --sample
// steps: the contact (virial) part of the stress only, as LAMMPS' compute pressure NULL virial,
// compressive-positive, so the shear stress of a positive shear rate is -sigma_xy.
//
//   shear_rheology [--n N] [--mu-s MU] [--seed SEED] [--erate RATE] [--strain GAMMA]
//                  [--sample STEPS] [--threads T]
#include "bench/bench_cli.hpp"
#include "bench/standard_scene.hpp"

#include "sim/observables.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

using namespace flowarrest::sim;

namespace {

struct Options {
    long n = 1000;
    double mu_s = 0.5;
    unsigned long seed = 1;
    double erate = 1e-3;
    double strain = 2.0;
    long sample = 1000;
    int threads = 1;
};

[[noreturn]] void usage_error(const std::string& message) {
    flowarrest::bench::usage_error("shear_rheology", message);
}

Options parse(int argc, char** argv) {
    Options o;
    flowarrest::bench::parse_options(
        argc, argv, "shear_rheology",
        "shear_rheology [--n N] [--mu-s MU] [--seed SEED] [--erate RATE] "
        "[--strain GAMMA] [--sample STEPS] [--threads T]",
        [&](const std::string& arg, const std::function<std::string()>& value) {
            if (arg == "--n")
                o.n = std::stol(value());
            else if (arg == "--mu-s")
                o.mu_s = std::stod(value());
            else if (arg == "--seed")
                o.seed = std::stoul(value());
            else if (arg == "--erate")
                o.erate = std::stod(value());
            else if (arg == "--strain")
                o.strain = std::stod(value());
            else if (arg == "--sample")
                o.sample = std::stol(value());
            else if (arg == "--threads")
                o.threads = std::stoi(value());
            else
                return false;
            return true;
        });
    if (o.n <= 0)
        usage_error("--n must be > 0");
    if (!(o.mu_s >= 0))
        usage_error("--mu-s must be >= 0");
    if (!(o.erate > 0))
        usage_error("--erate must be > 0");
    if (!(o.strain > 0))
        usage_error("--strain must be > 0");
    if (o.sample <= 0)
        usage_error("--sample must be > 0");
    if (o.threads <= 0)
        usage_error("--threads must be > 0");
    return o;
}

} // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    omp_set_num_threads(o.threads);
    std::unique_ptr<Simulation> sim = flowarrest::bench::prepare_standard_scene(
        o.n, o.mu_s, o.seed, ForceKernel::compact, o.erate);
    const double dt = sim->params().dt;
    const long steps = std::lround(o.strain / (o.erate * dt));
    std::puts("step\tstrain\tp\tshear_stress\tmu\tZ\tphi");
    for (long done = 0; done < steps;) {
        const long chunk = std::min(o.sample, steps - done);
        sim->run(chunk);
        done += chunk;
        const flowarrest::bench::ContactStressSample c =
            flowarrest::bench::sample_contact_stress(*sim);
        std::printf("%ld\t%.6f\t%.9e\t%.9e\t%.6f\t%.4f\t%.6f\n", done,
                    o.erate * dt * static_cast<double>(done), c.p, c.shear,
                    c.p > 0 ? c.shear / c.p : 0.0, c.z,
                    packing_fraction(sim->particles(), sim->cell()));
    }
    return 0;
}

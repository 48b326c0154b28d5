// bench_core: throughput of the DEM core on the standard scene of issue 2, chosen to compare
// like for like with LAMMPS GRANULAR (pair gran/hooke/history, fix nve/sphere,
// fix deform xy erate remap v). Prints one TSV row (with a header) per run; timings of the
// force loop, neighbor builds and integration go to stderr.
//
//   bench_core [--n N] [--mu-s MU] [--threads T] [--steps S] [--repeat R] [--seed SEED]
//              [--driver prescribed|stress] [--kernel compact|reference] [--inner-skin S]
//              [--balance time|pairs]
#include "bench/bench_cli.hpp"
#include "bench/standard_scene.hpp"

#include "sim/arrest_run.hpp"
#include "sim/cell_driver.hpp"
#include "sim/cell_dynamics.hpp"
#include "sim/observables.hpp"
#include "sim/preparation.hpp"
#include "sim/simulation.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <string>

using namespace flowarrest::sim;

namespace {

struct Options {
    long n = 10000;
    double mu_s = 0.5;
    int threads = 1;
    long steps = -1; // -1: 5000 for N >= 10000, 20000 below
    int repeat = 1;
    unsigned long seed = 1;
    std::string driver = "prescribed"; // or "stress": Parrinello-Rahman at the measured stress
    std::string kernel = "compact";    // or "reference" (the one-pass kernel, same bits)
    std::optional<double> inner_skin;  // unset: the library's default (SimulationParams)
    std::string balance = "time";      // or "pairs": the threads' split by listed pairs only
};

[[noreturn]] void usage_error(const std::string& message) {
    flowarrest::bench::usage_error("bench_core", message);
}

Options parse(int argc, char** argv) {
    Options o;
    flowarrest::bench::parse_options(
        argc, argv, "bench_core",
        "bench_core [--n N] [--mu-s MU] [--threads T] [--steps S] [--repeat R] "
        "[--seed SEED] [--driver prescribed|stress] [--kernel compact|reference] "
        "[--inner-skin S] [--balance time|pairs]",
        [&](const std::string& arg, const std::function<std::string()>& value) {
            if (arg == "--n")
                o.n = std::stol(value());
            else if (arg == "--mu-s")
                o.mu_s = std::stod(value());
            else if (arg == "--threads")
                o.threads = std::stoi(value());
            else if (arg == "--steps")
                o.steps = std::stol(value());
            else if (arg == "--repeat")
                o.repeat = std::stoi(value());
            else if (arg == "--seed")
                o.seed = std::stoul(value());
            else if (arg == "--driver")
                o.driver = value();
            else if (arg == "--kernel")
                o.kernel = value();
            else if (arg == "--inner-skin")
                o.inner_skin = std::stod(value());
            else if (arg == "--balance")
                o.balance = value();
            else
                return false;
            return true;
        });
    if (o.n <= 0)
        usage_error("--n must be > 0");
    if (o.threads <= 0)
        usage_error("--threads must be > 0");
    if (o.repeat <= 0)
        usage_error("--repeat must be > 0");
    if (o.steps < 0)
        o.steps = o.n >= 10000 ? 5000 : 20000;
    if (o.driver != "prescribed" && o.driver != "stress")
        usage_error("--driver must be prescribed or stress (got " + o.driver + ")");
    if (o.kernel != "compact" && o.kernel != "reference")
        usage_error("--kernel must be compact or reference (got " + o.kernel + ")");
    if (o.balance != "time" && o.balance != "pairs")
        usage_error("--balance must be time or pairs (got " + o.balance + ")");
    if (o.inner_skin && !(*o.inner_skin >= 0.0))
        usage_error("--inner-skin must be >= 0 (0 or >= the scene's skin 0.2: one list; got " +
                    std::to_string(*o.inner_skin) + ")");
    return o;
}

} // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    omp_set_num_threads(o.threads);

    std::puts("N\tmu_s\tthreads\tsteps\tseconds\tparticle_steps_per_s\tneighbor_rebuilds\t"
              "contacts_per_particle");
    for (int rep = 0; rep < o.repeat; ++rep) {
        std::unique_ptr<Simulation> scene = flowarrest::bench::prepare_standard_scene(
            o.n, o.mu_s, o.seed,
            o.kernel == "compact" ? ForceKernel::compact : ForceKernel::reference, 1e-3,
            o.inner_skin);
        Simulation& sim = *scene;
        sim.set_balance_by_time(o.balance == "time");
        sim.run(1000);
        if (o.driver == "stress") {
            // The cost of stress control: the same sheared state, now driven by the
            // Parrinello-Rahman cell at the stress it has (so that it keeps flowing).
            CellDynamicsParams cp;
            const Mat3 sigma = sim.stress();
            cp.applied_stress = 0.5 * (sigma + sigma.transpose());
            RunConfig sizes; // W = N m l^2 exactly as simulate sets it (docs/method.md section 4.4)
            sizes.n = o.n;
            cp.mass_w = ArrestRun::cell_mass(sizes);
            sim.set_driver(std::make_unique<ParrinelloRahman>(cp, sim.cell().h()));
        }

        const long rebuilds_before = sim.neighbor_rebuilds();
        const long filters_before = sim.inner_filters();
        const StepTimings before = sim.timings();
        const double t0 = omp_get_wtime();
        sim.run(o.steps);
        const double seconds = omp_get_wtime() - t0;
        const StepTimings after = sim.timings();

        const double throughput = static_cast<double>(o.n) * static_cast<double>(o.steps) / seconds;
        const double z = coordination_number(sim.force_sums().contacts, sim.particles().size());
        std::printf("%ld\t%.17g\t%d\t%ld\t%.6f\t%.6e\t%ld\t%.4f\n", o.n, o.mu_s, o.threads, o.steps,
                    seconds, throughput, sim.neighbor_rebuilds() - rebuilds_before, z);
        std::fflush(stdout);
        std::fprintf(stderr,
                     "bench_core: kernel %s; driver %s; inner skin %g; phi %.4f; listed pairs per "
                     "particle %.3f, in the force loop %.3f; inner refilterings %ld; "
                     "seconds in forces %.3f, neighbors %.3f, integration %.3f\n",
                     o.kernel.c_str(), o.driver.c_str(), sim.params().inner_skin,
                     packing_fraction(sim.particles(), sim.cell()),
                     static_cast<double>(sim.listed_pairs().size()) / static_cast<double>(o.n),
                     static_cast<double>(sim.pairs().size()) / static_cast<double>(o.n),
                     sim.inner_filters() - filters_before,
                     after.forces - before.forces, after.neighbors - before.neighbors,
                     after.integration - before.integration);
    }
    return 0;
}

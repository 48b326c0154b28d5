// Why two threads do not halve the integration (docs/performance.md, "Two threads on this
// machine"): the fused integration passes (kick_and_drift, then the second half kick) over N
// particles split in two halves, timed three ways, one OpenMP region per step as a run has:
//   serial  one thread integrates both halves (the library's one-thread path), no region;
//   split   two threads, one half each, inside a two-thread region;
//   solo    one thread integrates both halves inside a two-thread region, the other waits.
//   team_split, team_solo  the same two on the core's thread team (sim/thread_team.hpp), whose
//           workers wait by spinning instead of in the kernel (futex).
// and, for contrast, a plain loop of the same shape (u += c F, s += m u, x = h s, written
// here without the library) serial and split.
// Prints ns per particle-step of each. On an ideal two-core machine split is about half of
// serial and solo equals serial.
// Usage: region_probe [N] [steps]
#include "sim/cell.hpp"
#include "sim/integrator.hpp"
#include "sim/particles.hpp"
#include "sim/thread_team.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace flowarrest::sim;

namespace {

void fill(Particles& p, long n) {
    p.resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto k = static_cast<double>(i);
        p.s[i] = Vec3(1e-3 * std::fmod(k, 97.0), 2e-3 * std::fmod(k, 89.0), 5e-4 * std::fmod(k, 83.0));
        p.u[i] = Vec3(1e-3, 2e-3, -1e-3);
        p.omega[i] = Vec3(1e-4, 0.0, 1e-4);
        p.force[i] = Vec3(1e-5, 0.0, 0.0);
        p.torque[i] = Vec3(0.0, 1e-6, 0.0);
        p.radius[i] = 0.5;
        p.mass[i] = p.inv_mass[i] = 1.0;
        p.inv_inertia[i] = 10.0;
    }
}

// The plain loop over [begin, end): three streams read, three written, in components.
[[gnu::noinline]] void plain_loop(double* __restrict u, double* __restrict s, double* __restrict x,
                                  const double* __restrict f, const double* __restrict inv_mass,
                                  long begin, long end, double c, double m, double h) {
    for (long i = begin; i < end; ++i) {
        for (long d = 0; d < 3; ++d) {
            const long k = 3 * i + d;
            u[k] += c * inv_mass[i] * f[k];
            s[k] += m * u[k];
            x[k] = h * s[k];
        }
    }
}

} // namespace

int main(int argc, char** argv) {
    const long n = argc > 1 ? std::atol(argv[1]) : 10000;
    const long steps = argc > 2 ? std::atol(argv[2]) : 6000;
    if (n < 2 || steps < 1) {
        std::fprintf(stderr, "region_probe: usage: region_probe [N >= 2] [steps >= 1]\n");
        return 2;
    }
    const double dt = 0.02;
    Mat3 L = Mat3::Zero();
    L(0, 1) = 1e-4; // a sheared cell, as in a run
    Particles half[2];
    Cell cell[2] = {Cell(20.0 * Mat3::Identity(), L), Cell(20.0 * Mat3::Identity(), L)};
    fill(half[0], n / 2);
    fill(half[1], n - n / 2);
    NeighborList::DisplacementTest no_test; // rebuild_now: the list's test is not timed
    omp_set_num_threads(1); // the library calls below take their one-thread path
    const auto integrate = [&](int h, long step) {
        const DriftPlan plan = plan_drift(cell[h], dt, step);
        kick_and_drift(half[h], cell[h], plan, dt, true, no_test);
        kick_particles_and_kinetic_sum(half[h], L, dt, true, false);
    };
    std::puts("N\tmode\tns_per_particle_step");
    for (const std::string mode : {"serial", "split", "solo", "team_split", "team_solo", "serial",
                                   "split", "solo", "team_split", "team_solo"}) {
        const double t0 = omp_get_wtime();
        for (long s = 0; s < steps; ++s) {
            if (mode == "serial") {
                integrate(0, s);
                integrate(1, s);
                continue;
            }
            if (mode == "team_split" || mode == "team_solo") {
                run_team(2, [&](int t, int) {
                    if (mode == "team_split")
                        integrate(t, s);
                    else if (t == 0) {
                        integrate(0, s);
                        integrate(1, s);
                    }
                });
                continue;
            }
#pragma omp parallel num_threads(2)
            {
                const int t = omp_get_thread_num();
                if (mode == "split")
                    integrate(t, s);
                else if (t == 0) {
                    integrate(0, s);
                    integrate(1, s);
                }
            }
        }
        const double ns = (omp_get_wtime() - t0) / static_cast<double>(steps * n) * 1e9;
        std::printf("%ld\t%s\t%.3f\n", n, mode.c_str(), ns);
    }
    const auto plain = [&](int h) {
        plain_loop(half[h].u.data()->data(), half[h].s.data()->data(), half[h].x.data()->data(),
                   half[h].force.data()->data(), half[h].inv_mass.data(), 0,
                   static_cast<long>(half[h].size()), 0.5 * dt, 1e-3, 20.0);
    };
    for (const std::string mode : {"plain_serial", "plain_split", "plain_serial", "plain_split"}) {
        const double t0 = omp_get_wtime();
        for (long s = 0; s < steps; ++s) {
            if (mode == "plain_serial") {
                plain(0);
                plain(1);
                continue;
            }
#pragma omp parallel num_threads(2)
            {
                plain(omp_get_thread_num());
            }
        }
        const double ns = (omp_get_wtime() - t0) / static_cast<double>(steps * n) * 1e9;
        std::printf("%ld\t%s\t%.3f\n", n, mode.c_str(), ns);
    }
    return 0;
}

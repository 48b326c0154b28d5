// quench_bias: the pressure bias the volume quench and the volume drag add to a flowing run.
//   quench_bias MU_S TAU_OVER_P SEED CELL_MASS_FACTOR VOLUME_MASS_FACTOR T_MAX
//               [N [QUENCH [VOLUME_DAMPING [QUENCH_COUNT]]]]
// Runs the laptop scene (p_a = 1e-4, threshold 1e-7) under --control mixed with the quench
// (QUENCH: first or always, default always) and the volume drag (1/tau0, default 0), and over
// the second half of the run accounts for the momentum they removed from the volume mode. The
// volume equation W_v de/dt = V (p - p_a) + quench jumps - drag gives, over a span T,
//   <V (p - p_a)> T = W_v (e_end - e_start) + (impulse removed by quench and drag),
// so they shift the mean pressure by -impulse / (<V> T) exactly; the noisy time average of p
// itself (printed beside it) would need far longer runs to resolve that.
// Prints one TSV line: mu_s tau_over_p seed arrested t_end p_bias_rel mu_bias mean_p_rel
// mean_sxy_over_p_a end_term.
#include "sim/arrest_run.hpp"
#include "sim/observables.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace flowarrest::sim;

int main(int argc, char** argv) {
    if (argc < 7) {
        std::fprintf(stderr, "usage: quench_bias MU_S TAU_OVER_P SEED CELL_MASS_FACTOR "
                             "VOLUME_MASS_FACTOR T_MAX [N]\n");
        return 2;
    }
    RunConfig c;
    c.sim.contact.mu_s = std::stod(argv[1]);
    c.p_a = 1e-4;
    c.tau_a = std::stod(argv[2]) * c.p_a;
    c.seed = std::stoull(argv[3]);
    c.cell_mass_factor = std::stod(argv[4]);
    c.volume_mass_factor = std::stod(argv[5]);
    c.t_max = std::stod(argv[6]);
    c.n = argc > 7 ? std::stol(argv[7]) : 1000;
    c.control = ControlMode::mixed;
    const auto quench = volume_quench_from_string(argc > 8 ? argv[8] : "always");
    if (!quench || *quench == VolumeQuench::off) {
        std::fprintf(stderr, "quench_bias: QUENCH must be first or always\n");
        return 2;
    }
    c.volume_quench = *quench;
    c.volume_damping = argc > 9 ? std::stod(argv[9]) : 0.0;
    c.volume_quench_count = argc > 10 ? std::stol(argv[10]) : 2;
    c.arrest.gamma_dot_min = 1e-7;
    ArrestRun run(c);
    bool started = false;
    double damping0 = 0.0, impulse0 = 0.0, e0 = 0.0, t0 = 0.0, v_dt = 0.0, p_dt = 0.0, sxy_dt = 0.0;
    const long every = 100;
    const double span = every * c.sim.dt;
    run.advance(
        [&] {
            const Simulation& s = run.simulation();
            if (!started && s.time() >= 0.5 * c.t_max) {
                started = true;
                impulse0 = run.cell_driver().quench_impulse();
                damping0 = run.cell_driver().damping_impulse();
                e0 = s.cell().velocity_gradient().trace() / 3.0;
                t0 = s.time();
            } else if (started) {
                const Mat3 sigma = s.stress();
                v_dt += s.cell().volume() * span;
                p_dt += sigma.trace() / 3.0 * span;
                sxy_dt += sigma(0, 1) * span;
            }
            return false;
        },
        every);
    const Simulation& s = run.simulation();
    const double T = s.time() - t0;
    // Momentum the quench and the volume drag took out of the volume mode over the span.
    const double impulse = run.cell_driver().quench_impulse() - impulse0 +
                           run.cell_driver().damping_impulse() - damping0;
    const double e1 = s.cell().velocity_gradient().trace() / 3.0;
    const double w_v = run.cell_driver().volume_mass();
    // Bias of the mean pressure due to the quench alone, relative to p_a.
    const double p_bias = -impulse / v_dt / c.p_a;
    const double boundary = w_v * (e1 - e0) / v_dt / c.p_a; // the bounded end term
    // mu = tau/p: a relative pressure bias b shifts mu by -mu b.
    const double mu_bias = -(c.tau_a / c.p_a) * p_bias;
    std::printf("%g\t%g\t%llu\t%d\t%.6g\t%.3e\t%.3e\t%.5f\t%.5f\t%.1e\n", c.sim.contact.mu_s,
                c.tau_a / c.p_a, static_cast<unsigned long long>(c.seed),
                run.result().arrested ? 1 : 0, s.time(), p_bias, mu_bias, p_dt / T / c.p_a,
                sxy_dt / T / c.p_a, boundary);
    return 0;
}

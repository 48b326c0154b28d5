// simulate: one constant-stress DEM run of the paper's protocol, from a dilute start to
// arrest or to t_max. One TSV record on stdout; optional time series (TSV) file.
//   simulate [--scene FILE] [options]      (command-line options override the scene file)
#include "common/errors.hpp"

#include "apps/cli.hpp"
#include "sim/arrest_run.hpp"
#include "sim/trajectory_io.hpp"
#include "sim/version.hpp"
#include "sim/xyz_dump.hpp"

#include <boost/program_options.hpp>
#include <omp.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <unistd.h>
#include <utility>

namespace po = boost::program_options;
using namespace flowarrest;

namespace {

// Exit code of a run stopped by SIGINT or SIGTERM after writing its checkpoint.
constexpr int kExitInterrupted = 3;
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int) { g_signal = 1; }

constexpr const char* kRecordColumns =
    "mu_s\ttau_a\tp_a\tN\tseed\tarrested\tt_c\tt_max\tmu\tphi\tZ\tsteps\twall_s";

po::options_description options_of(sim::RunConfig& c, std::uint64_t& seed) {
    po::options_description d("Options (units: d, m, tau0 = sqrt(m/k_n), stresses k_n/d)");
    auto& ct = c.sim.contact;
    d.add_options()("n", po::value<long>(&c.n)->default_value(1000),
                    "particles (paper: 10000; 1000 here for a first try)")(
        "mu-s", po::value<double>(&ct.mu_s)->default_value(1.0),
        "Coulomb friction coefficient, >= 0")(
        "tau", po::value<double>(&c.tau_a)->default_value(0.0),
        "applied shear stress tau_a, xy (Cauchy under mixed and cauchy control: mu = tau/p_a)")(
        "p", po::value<double>(&c.p_a)->default_value(1e-4), "applied pressure p_a (paper 1e-4)")(
        "phi0", po::value<double>(&c.phi0)->default_value(0.05),
        "initial packing fraction (paper 0.05)")(
        "dt", po::value<double>(&c.sim.dt)->default_value(0.02), "time step (paper 0.02)")(
        "seed", po::value<std::uint64_t>(&seed)->default_value(1),
        "seed of diameters and positions")("t-max", po::value<double>(&c.t_max)->default_value(2e5),
                                           "end time if no arrest (paper 2e5 = 1e7 steps)")(
        "width", po::value<double>(&c.width)->default_value(0.1),
        "polydispersity: D in [(1-w), (1+w)]")(
        "k-t-ratio", po::value<double>()->default_value(2.0 / 7.0),
        "k_t / k_n")("gamma-n", po::value<double>(&ct.gamma_n)->default_value(0.1118),
                     "normal damping rate (e_n = 0.88)")("gamma-t-ratio",
                                                         po::value<double>()->default_value(0.5),
                                                         "gamma_t / gamma_n (LAMMPS default 1/2)")(
        "torque-arm", po::value<std::string>()->default_value("radius"),
        "radius (LAMMPS) or contact_point")(
        "skin", po::value<double>(&c.sim.skin)->default_value(0.2), "neighbour skin")(
        "cell-mass-factor", po::value<double>(&c.cell_mass_factor)->default_value(0.3, "0.3"),
        "W of the shear (non-volume) cell modes, in units of N m l^2")(
        "mass-reference-n", po::value<long>(&c.mass_reference_n)->default_value(1000),
        "l in the cell masses' unit N m l^2 is the jammed edge of this many particles (masses "
        "~ N, response times independent of N); 0 = this run's N (masses ~ N^(5/3))")(
        "cell-damping", po::value<double>(&c.cell_damping)->default_value(0.0),
        "cell drag rate, 1/tau0")(
        "control", po::value<std::string>()->default_value("mixed"),
        "stress control: pk2 (Parrinello-Rahman, PK2 deviator, see --reference), cauchy "
        "(all six components, Cauchy), mixed (volume on p, xy tilt on sigma_xy, shape held)")(
        "volume-mass-factor", po::value<double>(&c.volume_mass_factor)->default_value(0.01, "0.01"),
        "mass W_v of the isotropic (volume) cell mode, in units of N m l^2")(
        "volume-damping", po::value<double>(&c.volume_damping)->default_value(0.0),
        "drag on the volume mode only, 1/tau0 (with --volume-quench first: once it has fired)")(
        "volume-quench", po::value<std::string>()->default_value("first"),
        "zero the volume rate when it opposes its driving force (FIRE power test): off, "
        "first (the first --volume-quench-count overshoots: the collapse and its bounce) or "
        "always")("volume-quench-count", po::value<long>(&c.volume_quench_count)->default_value(2),
                  "overshoots quenched under --volume-quench first")(
        "reference", po::value<std::string>()->default_value("fixed"),
        "PK2 reference cell (control pk2): fixed, flip_consistent, reset_every, current")(
        "reference-reset", po::value<long>(&c.reference_reset_interval)->default_value(1000),
        "steps, for reset_every")("gamma-dot-min",
                                  po::value<double>(&c.arrest.gamma_dot_min)->default_value(1e-9),
                                  "arrest threshold (paper 1e-9)")(
        "arrest-rate", po::value<std::string>()->default_value("deviatoric"),
        "strain rate the arrest test reads: full sqrt(2 D:D) or deviatoric sqrt(2 D':D')")(
        "arrest-criterion", po::value<std::string>()->default_value("sustained"),
        "sustained (t_c = start of the first --sustain-time below the threshold) or "
        "first_crossing (the PRL: the first time below)")(
        "sustain-time", po::value<double>(&c.arrest.sustain_time)->default_value(100.0),
        "tau0 the rate must stay below the threshold (sustained criterion)")(
        "hold-time", po::value<double>(&c.hold_time)->default_value(0.0),
        "keep running this long after t_c")(
        "runaway-stretch", po::value<double>(&c.runaway_stretch)->default_value(8.0),
        "end a flowing run, censored, once the cell's largest/smallest singular value "
        "ratio exceeds this")("sampling", po::value<std::string>()->default_value("log"),
                              "time series grid: log or linear")(
        "samples-per-decade", po::value<double>(&c.samples_per_decade)->default_value(20.0),
        "log sampling")(
        "sample-interval", po::value<double>(&c.sample_interval)->default_value(100.0),
        "linear sampling, tau0")("mu-window", po::value<double>(&c.mu_window)->default_value(100.0),
                                 "mean mu over this window before t_c")(
        "threads", po::value<int>()->default_value(1),
        "OpenMP threads (results are identical for any count)")(
        "out", po::value<std::string>(),
        "write the run file (HDF5, H5MD layout; docs/simulate.md)")(
        "timeseries", po::value<std::string>(), "write the time series to this TSV file")(
        "dump", po::value<std::string>(),
        "trajectory in extended XYZ (OVITO), a frame per time-series sample")(
        "header", "print the TSV header line before the record")(
        "progress", "progress with ETA on stderr (default: when stderr is a terminal)")(
        "checkpoint-every", po::value<long>()->default_value(100000),
        "steps between checkpoints written into --out (atomically)")(
        "resume", po::value<std::string>(),
        "continue the run saved in this file (its parameters; --t-max may extend it)");
    return d;
}

// The value of a string option that names one of `choices`; anything else is bad input
// naming the option and the allowed names.
template <class E>
E parse_choice(const po::variables_map& vm, const std::string& option,
               std::initializer_list<std::pair<const char*, E>> choices) {
    const std::string value = vm[option].as<std::string>();
    std::string names;
    for (const auto& [name, e] : choices) {
        if (value == name)
            return e;
        names += (names.empty() ? "" : ", ") + std::string(name);
    }
    throw ConfigError("--" + option + " must be one of " + names + " (got " + value + ")");
}
// A choice named as the library names it (the name run files store).
template <class E> std::pair<const char*, E> named(E e) { return {sim::to_string(e), e}; }

sim::ParameterList parameter_list(const sim::RunConfig& c) {
    const auto& ct = c.sim.contact;
    auto f = [](double v) { return cli::format_number(v); };
    return {{"n", std::to_string(c.n)},
            {"width", f(c.width)},
            {"phi0", f(c.phi0)},
            {"seed", std::to_string(c.seed)},
            {"mu_s", f(ct.mu_s)},
            {"k_n", f(ct.k_n)},
            {"k_t", f(ct.k_t)},
            {"gamma_n", f(ct.gamma_n)},
            {"gamma_t", f(ct.gamma_t)},
            {"torque_arm", ct.torque_arm == sim::TorqueArm::radius ? "radius" : "contact_point"},
            {"dt", f(c.sim.dt)},
            {"skin", f(c.sim.skin)},
            {"sort_interval", std::to_string(c.sim.sort_interval)},
            {"drag", f(c.sim.drag)},
            {"finite_check_interval", std::to_string(c.sim.finite_check_interval)},
            {"max_overlap_ratio", f(c.sim.max_overlap_ratio)},
            {"p_a", f(c.p_a)},
            {"tau_a", f(c.tau_a)},
            {"cell_mass_factor", f(c.cell_mass_factor)},
            {"cell_mass", f(sim::ArrestRun::cell_mass(c))},
            {"mass_reference_n", std::to_string(c.mass_reference_n)},
            {"cell_damping", f(c.cell_damping)},
            {"reference", sim::to_string(c.reference)},
            {"reference_reset_interval", std::to_string(c.reference_reset_interval)},
            {"control", sim::to_string(c.control)},
            {"volume_mass_factor", f(c.volume_mass_factor)},
            {"volume_mass", f(sim::ArrestRun::volume_mass(c))},
            {"volume_damping", f(c.volume_damping)},
            {"volume_quench", sim::to_string(c.volume_quench)},
            {"volume_quench_count", std::to_string(c.volume_quench_count)},
            {"t_max", f(c.t_max)},
            {"hold_time", f(c.hold_time)},
            {"runaway_width_factor", f(c.runaway_width_factor)},
            {"runaway_stretch", f(c.runaway_stretch)},
            {"gamma_dot_min", f(c.arrest.gamma_dot_min)},
            {"mobile_gamma_dot", f(c.arrest.mobile_gamma_dot)},
            {"mobile_phi", f(c.arrest.mobile_phi)},
            {"sustain_time", f(c.arrest.sustain_time)},
            {"arrest_rate", sim::to_string(c.arrest.rate)},
            {"arrest_criterion", sim::to_string(c.arrest.criterion)},
            {"mu_window", f(c.mu_window)},
            {"mu_every", std::to_string(c.mu_every)},
            {"sampling", c.sampling == sim::Sampling::linear ? "linear" : "log"},
            {"samples_per_decade", f(c.samples_per_decade)},
            {"sample_interval", f(c.sample_interval)}};
}

std::string parameters_line(const sim::RunConfig& c) {
    std::string out = std::string("simulate ") + kVersion;
    for (const auto& [k, v] : parameter_list(c))
        out += " " + k + "=" + v;
    return out;
}

std::string timeseries_text(const sim::ArrestRun& run) {
    std::string out = "# " + parameters_line(run.config()) + "\n";
    out += "t\tgamma_dot\tvolumetric_rate\tgamma_dot_full\tphi\tp\ttau\tmu\tZ\tsliding_fraction\t"
           "ke_translational\tke_rotational";
    for (const char* m : {"h", "cauchy", "pk2"})
        for (const char* ij : {"xx", "xy", "xz", "yy", "yz", "zz"}) {
            out += '\t';
            out += m;
            out += '_';
            out += ij;
        }
    out += "\n";
    const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    for (const auto& s : run.samples()) {
        const double v[] = {
            s.t,  s.gamma_dot, s.volumetric_rate,  s.gamma_dot_full,   s.phi,          s.p, s.tau,
            s.mu, s.Z,         s.sliding_fraction, s.ke_translational, s.ke_rotational};
        for (std::size_t k = 0; k < std::size(v); ++k) {
            if (k)
                out += '\t';
            out += cli::format_number(v[k]);
        }
        for (const sim::Mat3* m : {&s.h, &s.cauchy, &s.pk2})
            for (const auto& e : idx) {
                out += '\t';
                out += cli::format_number((*m)(e[0], e[1]));
            }
        out += '\n';
    }
    return out;
}

int body(int argc, char** argv) {
    sim::RunConfig config;
    std::uint64_t seed = 1;
    po::options_description general("General");
    general.add_options()("help,h", "this help")("version", "print the version")(
        "scene", po::value<std::string>(),
        "INI scene file with any of the options below (key = value)");
    po::options_description model = options_of(config, seed);
    po::options_description all;
    all.add(general).add(model);
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, all), vm);
    if (vm.count("help")) {
        std::cout << "usage: simulate [--scene FILE] [options]\n"
                     "One run of the paper's protocol; prints one TSV record:\n  "
                  << kRecordColumns
                  << "\nt_c is the arrest time, or the end time of a censored run (arrested = 0).\n"
                     "Exit codes: 0 finished (arrested, censored at t_max, or censored early by a "
                     "runaway\n"
                     "flow, with a warning), 2 bad input, 1 blown-up run or\n"
                     "I/O failure, 3 stopped by SIGINT/SIGTERM after writing a checkpoint.\n\n"
                  << general << "\n"
                  << model;
        return cli::kExitOk;
    }
    if (vm.count("version")) {
        std::cout << "simulate (flowarrest) " << kVersion << "\n";
        return cli::kExitOk;
    }
    if (vm.count("scene")) {
        const std::string path = vm["scene"].as<std::string>();
        std::ifstream in(path);
        if (!in)
            throw ConfigError("scene " + path + ": cannot open for reading");
        try {
            const auto parsed = po::parse_config_file(in, model, false);
            po::variables_map
                scene_only; // converts every value, even those the command line overrides
            po::store(parsed, scene_only);
            po::store(parsed, vm); // values already given on the command line win
        } catch (const po::error& e) {
            throw ConfigError("scene " + path + ": " + e.what());
        }
    }
    po::notify(vm);
    config.seed = seed;
    auto& ct = config.sim.contact;
    ct.k_t = vm["k-t-ratio"].as<double>() * ct.k_n;
    ct.gamma_t = vm["gamma-t-ratio"].as<double>() * ct.gamma_n;
    ct.torque_arm = parse_choice<sim::TorqueArm>(
        vm, "torque-arm",
        {{"radius", sim::TorqueArm::radius}, {"contact_point", sim::TorqueArm::contact_point}});
    using sim::ArrestCriterion, sim::ArrestRate, sim::ControlMode, sim::ReferencePolicy,
        sim::VolumeQuench;
    config.reference = parse_choice<ReferencePolicy>(
        vm, "reference",
        {named(ReferencePolicy::fixed), named(ReferencePolicy::flip_consistent),
         named(ReferencePolicy::reset_every), named(ReferencePolicy::current)});
    config.control = parse_choice<ControlMode>(
        vm, "control",
        {named(ControlMode::pk2), named(ControlMode::cauchy), named(ControlMode::mixed)});
    config.volume_quench = parse_choice<VolumeQuench>(
        vm, "volume-quench",
        {named(VolumeQuench::off), named(VolumeQuench::first), named(VolumeQuench::always)});
    config.arrest.rate = parse_choice<ArrestRate>(
        vm, "arrest-rate", {named(ArrestRate::full), named(ArrestRate::deviatoric)});
    config.arrest.criterion = parse_choice<ArrestCriterion>(
        vm, "arrest-criterion",
        {named(ArrestCriterion::sustained), named(ArrestCriterion::first_crossing)});
    config.sampling = parse_choice<sim::Sampling>(
        vm, "sampling", {{"log", sim::Sampling::logarithmic}, {"linear", sim::Sampling::linear}});
    const int threads = vm["threads"].as<int>();
    if (threads < 1)
        throw ConfigError("--threads must be >= 1 (got " + std::to_string(threads) + ")");
    omp_set_num_threads(threads);

    std::unique_ptr<sim::ArrestRun> owned;
    std::string out_path = vm.count("out") ? vm["out"].as<std::string>() : "";
    if (vm.count("resume")) {
        // The saved run's own parameters; only run-control options may be given with it.
        for (const auto& option : model.options()) {
            const std::string name = option->long_name();
            const std::set<std::string> allowed{
                "t-max",    "out",     "timeseries",       "dump",  "header",
                "progress", "threads", "checkpoint-every", "resume"};
            if (vm.count(name) && !vm[name].defaulted() && !allowed.count(name))
                throw ConfigError(
                    "--" + name +
                    " cannot be combined with --resume (the run keeps its parameters)");
        }
        const std::string path = vm["resume"].as<std::string>();
        sim::SavedRun saved = sim::read_checkpoint(path);
        if (!vm["t-max"].defaulted()) {
            if (!(config.t_max >= saved.config.t_max))
                throw ConfigError("--t-max with --resume must be >= the run's t_max " +
                                  cli::format_number(saved.config.t_max));
            saved.config.t_max = config.t_max;
        }
        config = saved.config;
        owned = std::make_unique<sim::ArrestRun>(config, saved.checkpoint);
        if (out_path.empty())
            out_path = path;
    } else {
        throw_if_invalid(config.validate());
        owned = std::make_unique<sim::ArrestRun>(config);
    }
    sim::ArrestRun& run = *owned;
    std::unique_ptr<sim::XyzDump> dump;
    if (vm.count("dump")) {
        dump = std::make_unique<sim::XyzDump>(vm["dump"].as<std::string>());
        dump->write_frame(run.simulation());
        run.set_sample_observer(
            [&](const sim::ArrestRun& r) { dump->write_frame(r.simulation()); });
    }
    const bool progress = vm.count("progress") || isatty(STDERR_FILENO);
    const long checkpoint_every = vm["checkpoint-every"].as<long>();
    if (checkpoint_every < 1)
        throw ConfigError("--checkpoint-every must be >= 1 (got " +
                          std::to_string(checkpoint_every) + ")");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    auto last = std::chrono::steady_clock::now();
    const auto start = last;
    long last_checkpoint = run.simulation().step_count();
    auto pause = [&]() {
        if (g_signal)
            return true;
        const long step = run.simulation().step_count();
        if (!out_path.empty() && step - last_checkpoint >= checkpoint_every) {
            sim::write_run_file(out_path, run, parameter_list(config), kVersion);
            last_checkpoint = step;
        }
        if (!progress)
            return false;
        const auto now = std::chrono::steady_clock::now();
        if (now - last < std::chrono::seconds(2))
            return false;
        last = now;
        const double t = run.simulation().time();
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const auto& smp = run.samples().back();
        std::fprintf(stderr,
                     "simulate: t %.4g / %.4g (%.1f%%), gamma_dot %.3g, phi %.4f, ETA %.0f s\n", t,
                     config.t_max, 100.0 * t / config.t_max, smp.gamma_dot, smp.phi,
                     elapsed * (config.t_max - t) / std::max(t, 1e-300));
        return false;
    };
    run.advance(pause, 1000);
    if (!run.finished()) {
        // Interrupted by SIGINT or SIGTERM: save and stop cleanly.
        if (out_path.empty())
            throw IoError("interrupted by a signal at step " +
                          std::to_string(run.simulation().step_count()) +
                          "; no --out file to checkpoint into");
        sim::write_run_file(out_path, run, parameter_list(config), kVersion);
        if (dump)
            dump->finish(); // the frames up to the interruption
        std::fprintf(
            stderr,
            "simulate: interrupted at step %ld; checkpoint written to %s (resume with --resume)\n",
            run.simulation().step_count(), out_path.c_str());
        return kExitInterrupted;
    }
    const sim::RunResult r = run.result();
    if (r.runaway)
        std::fprintf(
            stderr,
            "simulate: warning: runaway flow: at t = %.6g the cell became too thin or too "
            "stretched (--runaway-stretch) to continue (PK2 and full Cauchy control have "
            "no steady flow; --control mixed has); recorded as censored at t_c = %.6g < t_max\n",
            r.t_end, r.t_end);

    if (!out_path.empty())
        sim::write_run_file(out_path, run, parameter_list(config), kVersion);
    if (dump)
        dump->finish();
    if (vm.count("timeseries"))
        cli::write_output(vm["timeseries"].as<std::string>(), timeseries_text(run));
    std::ostringstream out;
    if (vm.count("header"))
        out << "# simulate " << kVersion << "\n" << kRecordColumns << "\n";
    const double t_c = r.arrested ? r.t_c : r.t_end;
    out << cli::format_number(ct.mu_s) << '\t' << cli::format_number(config.tau_a) << '\t'
        << cli::format_number(config.p_a) << '\t' << config.n << '\t' << config.seed << '\t'
        << (r.arrested ? 1 : 0) << '\t' << cli::format_number(t_c) << '\t'
        << cli::format_number(r.t_max) << '\t' << cli::format_number(r.mu) << '\t'
        << cli::format_number(r.phi) << '\t' << cli::format_number(r.Z) << '\t' << r.steps << '\t'
        << cli::format_number(r.wall_seconds) << '\n';
    cli::write_output("-", out.str());
    return cli::kExitOk;
}

} // namespace

int main(int argc, char** argv) { return cli::run_main("simulate", body, argc, argv); }

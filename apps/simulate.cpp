// simulate: one constant-stress DEM run of the paper's protocol, from a dilute start to
// arrest or to t_max. One TSV record on stdout; optional time series (TSV) file.
//   simulate [--scene FILE] [options]      (command-line options override the scene file)
#include "common/errors.hpp"

#include "apps/cli.hpp"
#include "apps/simulate_options.hpp"
#include "sim/arrest_run.hpp"
#include "sim/run_record.hpp"
#include "sim/trajectory_io.hpp"
#include "common/version.hpp"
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
#include <string>
#include <type_traits>
#include <unistd.h>
#include <utility>

namespace po = boost::program_options;
using namespace flowarrest;

namespace {

// Exit code of a run stopped by SIGINT or SIGTERM after writing its checkpoint.
constexpr int kExitInterrupted = 3;
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int) { g_signal = 1; }

// The record as one TSV line: reals as format_number writes them, the rest as integers.
std::string record_line(const sim::RunRecord& record) {
    std::string line;
    sim::visit_record_fields(record, [&](sim::RecordFieldName, const auto& v) {
        if (!line.empty())
            line += '\t';
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
            line += cli::format_number(v);
        else
            line += std::to_string(v);
    });
    return line;
}

std::string parameters_line(const sim::RunConfig& c) {
    std::string out = std::string("simulate ") + kVersion;
    for (const auto& [k, v] : cli::parameter_list(c))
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

void print_help(cli::SimulateOptions& options) {
    std::cout << "usage: simulate [--scene FILE] [options]\n"
                 "One run of the paper's protocol; prints one TSV record:\n  "
              << sim::record_columns_line()
              << "\nt_c is the arrest time, or the end time of a censored run (arrested = 0).\n"
                 "Exit codes: 0 finished (arrested, censored at t_max, or censored early by a "
                 "runaway\n"
                 "flow, with a warning), 2 bad input, 1 blown-up run or\n"
                 "I/O failure, 3 stopped by SIGINT/SIGTERM after writing a checkpoint.\n\n"
              << options.general() << "\n"
              << options.model() << "\n"
              << cli::presets_help();
}

// The run to advance: a new one from the options, or a saved one (--resume) with its own
// parameters, where only run-control options may be given and t_max may grow.
struct PreparedRun {
    std::unique_ptr<sim::ArrestRun> run;
    std::string out_path; // "" = no run file
};
PreparedRun prepare_run(cli::SimulateOptions& options) {
    const po::variables_map& vm = options.values();
    sim::RunConfig& config = options.config();
    PreparedRun prepared;
    prepared.out_path = vm.count("out") ? vm["out"].as<std::string>() : "";
    if (!vm.count("resume")) {
        throw_if_invalid(config.validate());
        for (const std::string& w : config.warnings())
            std::fprintf(stderr, "simulate: warning: %s\n", w.c_str());
        prepared.run = std::make_unique<sim::ArrestRun>(config);
        return prepared;
    }
    for (const auto& option : options.model().options()) {
        const std::string name = option->long_name();
        const std::set<std::string> allowed{"t-max",    "out",     "timeseries",       "dump",  "header",
                                            "progress", "threads", "checkpoint-every", "resume"};
        if (vm.count(name) && !vm[name].defaulted() && !allowed.count(name))
            throw ConfigError("--" + name +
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
    prepared.run = std::make_unique<sim::ArrestRun>(config, saved.checkpoint);
    if (prepared.out_path.empty())
        prepared.out_path = path;
    return prepared;
}

// Advances the run to its end or to a signal, writing the run file every checkpoint_every
// steps and, with progress, a line to stderr every 2 s. Returns run.finished().
bool advance_with_checkpoints(sim::ArrestRun& run, const std::string& out_path,
                              long checkpoint_every, bool progress) {
    const sim::RunConfig& config = run.config();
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
            sim::write_run_file(out_path, run, cli::parameter_list(config), kVersion);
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
    return run.advance(pause, 1000);
}

// Interrupted by SIGINT or SIGTERM: save and stop cleanly.
int save_interrupted(sim::ArrestRun& run, const std::string& out_path, sim::XyzDump* dump) {
    if (out_path.empty())
        throw IoError("interrupted by a signal at step " +
                      std::to_string(run.simulation().step_count()) +
                      "; no --out file to checkpoint into");
    sim::write_run_file(out_path, run, cli::parameter_list(run.config()), kVersion);
    if (dump)
        dump->finish(); // the frames up to the interruption
    std::fprintf(stderr,
                 "simulate: interrupted at step %ld; checkpoint written to %s (resume with --resume)\n",
                 run.simulation().step_count(), out_path.c_str());
    return kExitInterrupted;
}

// A finished run: its run file, dump and time series, then the record on stdout.
int report_finished(const sim::ArrestRun& run, const std::string& out_path, sim::XyzDump* dump,
                    const po::variables_map& vm) {
    const sim::RunResult r = run.result();
    if (r.runaway)
        std::fprintf(
            stderr,
            "simulate: warning: runaway flow: at t = %.6g the cell became too thin or too "
            "stretched (--runaway-stretch) to continue (PK2 and full Cauchy control have "
            "no steady flow; --control mixed has); recorded as censored at t_c = %.6g < t_max\n",
            r.t_end, r.t_end);
    if (!out_path.empty())
        sim::write_run_file(out_path, run, cli::parameter_list(run.config()), kVersion);
    if (dump)
        dump->finish();
    if (vm.count("timeseries"))
        cli::write_output(vm["timeseries"].as<std::string>(), timeseries_text(run));
    std::ostringstream out;
    if (vm.count("header"))
        out << "# simulate " << kVersion << "\n" << sim::record_columns_line() << "\n";
    out << record_line(sim::make_run_record(run)) << '\n';
    cli::write_output("-", out.str());
    return cli::kExitOk;
}

int body(int argc, char** argv) {
    cli::SimulateOptions options;
    options.parse_command_line(argc, argv);
    if (options.has("help")) {
        print_help(options);
        return cli::kExitOk;
    }
    if (options.has("record-columns")) {
        std::cout << sim::record_columns_line() << "\n";
        return cli::kExitOk;
    }
    if (options.has("version")) {
        std::cout << "simulate (flowarrest) " << kVersion << "\n";
        return cli::kExitOk;
    }
    if (options.has("scene"))
        options.add_scene_file(options.values()["scene"].as<std::string>());
    options.finish();
    const po::variables_map& vm = options.values();
    const int threads = vm["threads"].as<int>();
    if (threads < 1)
        throw ConfigError("--threads must be >= 1 (got " + std::to_string(threads) + ")");
    omp_set_num_threads(threads);

    PreparedRun prepared = prepare_run(options);
    sim::ArrestRun& run = *prepared.run;
    // After the run is known to be valid, so that bad input still gets one line.
    for (const std::string& name : options.preset_shadowed())
        std::cerr << "simulate: note: --preset " << run.config().preset << " would set --"
                  << name << "; the scene or the command line gives it, and that value is used\n";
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
    if (!advance_with_checkpoints(run, prepared.out_path, checkpoint_every, progress))
        return save_interrupted(run, prepared.out_path, dump.get());
    return report_finished(run, prepared.out_path, dump.get(), vm);
}

} // namespace

int main(int argc, char** argv) { return cli::run_main("simulate", body, argc, argv); }

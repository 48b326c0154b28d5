// simulate's options and their conversion to a RunConfig (apps/simulate_options.hpp).
#include "apps/simulate_options.hpp"

#include "common/errors.hpp"

#include "apps/cli.hpp"
#include "sim/run_config_fields.hpp"

#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

namespace po = boost::program_options;

namespace flowarrest::cli {

namespace {

po::options_description model_options(sim::RunConfig& c, std::uint64_t& seed) {
    po::options_description d("Options (units: d, m, tau0 = sqrt(m/k_n), stresses k_n/d)");
    auto& ct = c.sim.contact;
    d.add_options()("preset", po::value<std::string>(),
                    "fast, default or paper: a set of values for the options not given "
                    "(below; a scene or an explicit option wins)")(
        "n", po::value<long>(&c.n)->default_value(1000),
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
        "inner-skin", po::value<double>(&c.sim.inner_skin)->default_value(0.02, "0.02"),
        "below --skin: the force loop walks only the listed pairs within R_i + R_j + "
        "inner-skin, refiltered as they move (cost only: the same bits); 0 or >= skin: one "
        "list")(
        "sort-interval", po::value<long>(&c.sim.sort_interval)->default_value(1000),
        "steps between spatial sorts of the particles (at a list rebuild; 0 = never): cost, "
        "and the order of summation")(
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
        "mobile-gamma-dot", po::value<double>(&c.arrest.mobile_gamma_dot)->default_value(1e-6),
        "the arrest search starts once the rate has exceeded this (or phi 0.5); scale it with "
        "sqrt(p_a) like the threshold")(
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
        "threads of one run (results are identical for any count; they wait by spinning, so "
        "independent runs side by side should take one each)")(
        "out", po::value<std::string>(),
        "write the run file (HDF5, H5MD layout; docs/simulate.md)")(
        "timeseries", po::value<std::string>(), "write the time series to this TSV file")(
        "dump", po::value<std::string>(),
        "trajectory in extended XYZ (OVITO), a frame per time-series sample")(
        "header", "print the TSV header line before the record")(
        "record-columns", "print the record's column names (one TSV line) and exit")(
        "progress", "progress with ETA on stderr (default: when stderr is a terminal)")(
        "checkpoint-every", po::value<long>()->default_value(100000),
        "steps between checkpoints written into --out (atomically)")(
        "resume", po::value<std::string>(),
        "continue the run saved in this file (its parameters; --t-max may extend it)");
    return d;
}

// The value of a string option that names one of `choices` (cli::parse_choice).
template <class E>
E parse_choice(const po::variables_map& vm, const std::string& option,
               std::initializer_list<std::pair<const char*, E>> choices) {
    return cli::parse_choice<E>(option, vm[option].as<std::string>(), choices);
}
// A choice named as the library names it (the name run files store).
template <class E> std::pair<const char*, E> named(E e) { return {sim::to_string(e), e}; }

} // namespace

SimulateOptions::SimulateOptions() : general_("General"), model_(model_options(config_, seed_)) {
    general_.add_options()("help,h", "this help")("version", "print the version")(
        "scene", po::value<std::string>(),
        "INI scene file with any of the options below (key = value)");
}

void SimulateOptions::parse_command_line(int argc, const char* const* argv) {
    po::options_description all;
    all.add(general_).add(model_);
    po::store(po::parse_command_line(argc, argv, all), vm_);
}

void SimulateOptions::add_scene(std::istream& in, const std::string& source) {
    std::stringstream text;
    text << in.rdbuf();
    std::istringstream lines(text.str());
    long number = 0;
    for (std::string line; std::getline(lines, line);) {
        ++number;
        const std::string content = line.substr(0, line.find('#')); // comments may hold anything
        if (const auto p = placeholder_in(content); !p.empty())
            throw ConfigError(source + " line " + std::to_string(number) + ": a %name% sequence (" +
                              std::string(p) + ") is not accepted");
    }
    text.clear(); // an empty scene sets failbit on the copy
    text.seekg(0);
    try {
        const auto parsed = po::parse_config_file(text, model_, false);
        po::variables_map scene_only; // converts every value, even those the command line overrides
        po::store(parsed, scene_only);
        po::store(parsed, vm_); // values already given on the command line win
    } catch (const po::error& e) {
        throw ConfigError(source + ": " + e.what());
    }
}

void SimulateOptions::add_scene_file(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw ConfigError("scene " + path + ": cannot open for reading");
    add_scene(in, "scene " + path);
}

const std::vector<Preset>& presets() {
    static const std::vector<Preset> all = {
        {"default", "the defaults above, unchanged", {}},
        {"fast",
         "the defaults with dt = 0.06: 3x less wall time per run (2.87-3.48x measured); phi, mu "
         "and the t_c distribution of the laptop scene within a 24-seed group's statistical "
         "error (docs/speed-accuracy.md)",
         {{"dt", "0.06"}}},
        {"paper",
         "the PRL's scene (data/scenes/paper.ini): N = 1e4, t_max = 2e5 (1e7 steps), "
         "dt = 0.02, p = 1e-4, phi0 = 0.05, width 0.1, under the PRL's six-component cell "
         "(control cauchy: its mu_1 = 0.355 at mu_s = 1 against the PRL's mu_c = 0.35, "
         "docs/reproduction.md); arrest threshold 1e-7, since the PRL's 1e-9 lies below "
         "that cell's arrested floor at N = 1e4 (3.0e-8, docs/simulate.md)",
         {{"n", "10000"},
          {"t-max", "2e5"},
          {"dt", "0.02"},
          {"p", "1e-4"},
          {"phi0", "0.05"},
          {"width", "0.1"},
          {"control", "cauchy"},
          {"gamma-dot-min", "1e-7"}}},
    };
    return all;
}

std::string presets_help() {
    std::string out = "Presets (--preset; a scene file or an explicit option wins):\n";
    for (const Preset& p : presets()) {
        out += "  " + p.name + ": " + p.what;
        if (!p.values.empty()) {
            out += "\n      sets";
            for (const auto& [k, v] : p.values)
                out += " --" + k + " " + v;
        }
        out += "\n";
    }
    return out;
}

void SimulateOptions::finish() {
    // A preset fills the options neither the command line nor the scene gave: po::store keeps
    // the values stored first and replaces only defaults.
    if (vm_.count("preset")) {
        const std::string name = vm_["preset"].as<std::string>();
        const auto p = std::find_if(presets().begin(), presets().end(),
                                    [&](const Preset& x) { return x.name == name; });
        if (p == presets().end())
            throw ConfigError("--preset must be fast, default or paper (got '" + name + "')");
        std::vector<std::string> tokens;
        for (const auto& [k, v] : p->values) {
            if (given(k))
                preset_shadowed_.push_back(k);
            tokens.push_back("--" + k);
            tokens.push_back(v);
        }
        po::store(po::command_line_parser(tokens).options(model_).run(), vm_);
        config_.preset = name;
    }
    po::notify(vm_);
    config_.seed = seed_;
    auto& ct = config_.sim.contact;
    ct.k_t = vm_["k-t-ratio"].as<double>() * ct.k_n;
    ct.gamma_t = vm_["gamma-t-ratio"].as<double>() * ct.gamma_n;
    ct.torque_arm = parse_choice<sim::TorqueArm>(
        vm_, "torque-arm",
        {{"radius", sim::TorqueArm::radius}, {"contact_point", sim::TorqueArm::contact_point}});
    using sim::ArrestCriterion, sim::ArrestRate, sim::ControlMode, sim::ReferencePolicy,
        sim::VolumeQuench;
    config_.reference = parse_choice<ReferencePolicy>(
        vm_, "reference",
        {named(ReferencePolicy::fixed), named(ReferencePolicy::flip_consistent),
         named(ReferencePolicy::reset_every), named(ReferencePolicy::current)});
    config_.control = parse_choice<ControlMode>(
        vm_, "control",
        {named(ControlMode::pk2), named(ControlMode::cauchy), named(ControlMode::mixed)});
    config_.volume_quench = parse_choice<VolumeQuench>(
        vm_, "volume-quench",
        {named(VolumeQuench::off), named(VolumeQuench::first), named(VolumeQuench::always)});
    config_.arrest.rate = parse_choice<ArrestRate>(
        vm_, "arrest-rate", {named(ArrestRate::full), named(ArrestRate::deviatoric)});
    config_.arrest.criterion = parse_choice<ArrestCriterion>(
        vm_, "arrest-criterion",
        {named(ArrestCriterion::sustained), named(ArrestCriterion::first_crossing)});
    config_.sampling = parse_choice<sim::Sampling>(
        vm_, "sampling", {{"log", sim::Sampling::logarithmic}, {"linear", sim::Sampling::linear}});
}

sim::ParameterList parameter_list(const sim::RunConfig& c) {
    sim::ParameterList out;
    sim::visit_config_fields(c, [&](const char* name, const auto& v, sim::Stored) {
        using T = std::decay_t<decltype(v)>;
        std::string text;
        if constexpr (std::is_same_v<T, double>)
            text = format_number(v);
        else if constexpr (std::is_same_v<T, std::string>)
            text = v;
        else if constexpr (std::is_same_v<T, sim::Sampling>)
            text = v == sim::Sampling::linear ? "linear" : "log"; // the option's spelling
        else if constexpr (std::is_enum_v<T>)
            text = sim::to_string(v);
        else
            text = std::to_string(v);
        out.emplace_back(name, text);
    });
    // Derived, for the reader: the cell masses the factors resolve to.
    out.emplace_back("cell_mass", format_number(sim::ArrestRun::cell_mass(c)));
    out.emplace_back("volume_mass", format_number(sim::ArrestRun::volume_mass(c)));
    return out;
}

} // namespace flowarrest::cli

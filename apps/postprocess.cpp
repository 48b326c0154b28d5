// postprocess: the statistics of arrest from arrest times of any source.
//   postprocess SUBCOMMAND [options] [FILE...]      (FILE "-" or absent: stdin)
// Subcommands: lognormal, compare, survival, bootstrap, ensemble, powerlaw, boundary, campaign,
// ks. TSV on stdout.
#include "common/errors.hpp"

#include "apps/cli.hpp"
#include "apps/postprocess_commands.hpp"
#include "sim/trajectory_io.hpp"
#include "common/version.hpp"

#include <algorithm>
#include <boost/program_options.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <tuple>

namespace po = boost::program_options;
using namespace flowarrest;

namespace {

constexpr const char* kUsage = R"(usage: postprocess SUBCOMMAND [options] [FILE...]

Subcommands (one sample of arrest times; FILE is numbers one per line, TSV or CSV):
  lognormal   censored log-normal MLE: m, s, standard errors, mean, variance, median
  compare     log-normal against exponential, power law and stretched exponential (Vuong)
  survival    Kaplan-Meier survival function C(t_c) with a Greenwood band
  bootstrap   mean t_c and Delta = std/mean with percentile and BCa intervals
  campaign    the adaptive campaign's next round from simulate's records at --mu-s: the runs
              to start or extend (repro/campaign.sh runs them; docs/campaign.md)
  ks          two samples (FILE_A FILE_B): exact two-sample Kolmogorov-Smirnov D and p of
              their arrest times (censored runs left out and counted)
Subcommands over tables:
  ensemble    simulate's TSV records or HDF5 run files grouped by (mu_s, tau_a)
  powerlaw    fit tbar - t0 = A (mu_c - mu)^-alpha per mu_s (reads ensemble's output)
  boundary    where a 0/1 outcome (arrested by --by-time T; log_slope <= X of
              bench/flow_state.sh) changes with the ratio: logistic midpoint x50 and width
              with profile-likelihood intervals, per (mu_s, N) (records or any table)

Censoring: a column 'arrested' (1 = arrested at t, 0 = still flowing at t) wherever present,
or --t-max T (times >= T are censored at T). Output: TSV with one header line (--json for
JSON); numbers read back exactly; NA marks an undefined value.
Exit codes: 0 success, 2 usage error or bad input (a file that cannot be read, is
malformed or holds a bad value), 1 failed fit or failed write.
)";

// A text table, or simulate's HDF5 run file as a one-row table of its record.
cli::Table load_table(const std::string& path) {
    if (path == "-" || !sim::is_hdf5_file(path))
        return cli::read_table_file(path);
    const sim::RunRecord r = sim::read_run_record(path);
    cli::Table t;
    t.source = path;
    sim::visit_record_fields(r, [&](sim::RecordFieldName name, const auto& v) {
        t.columns.push_back(name.column);
        t.values.push_back({static_cast<double>(v)});
    });
    t.lines = {1};
    t.first_bad_row.assign(t.columns.size(), -1);
    t.first_bad_text.assign(t.columns.size(), "");
    return t;
}

// The option groups, shown in --help in this order.
struct PostprocessOptions {
    po::options_description common{"Options"};
    po::options_description sample{"Sample (lognormal, compare, survival, bootstrap, ks)"};
    po::options_description fit{"powerlaw"};
    po::options_description plan{"campaign"};
    po::options_description boundary{"boundary"};
};
void add_options(PostprocessOptions& o) {
    po::options_description& common = o.common;
    po::options_description& sample = o.sample;
    po::options_description& fit = o.fit;
    po::options_description& plan = o.plan;
    common.add_options()("help,h", "this help")(
        "out,o", po::value<std::string>()->default_value("-"),
        "output file (written atomically), - = stdout")("json", "JSON instead of TSV");
    sample.add_options()("column", po::value<std::string>()->default_value(""),
                         "column of times (default t_c, else t, else the first)")(
        "arrested-column", po::value<std::string>()->default_value(""),
        "column of arrest flags (default 'arrested' when present)")("t-max", po::value<double>(),
                                                                    "censor times >= T at T")(
        "x-min", po::value<double>()->default_value(0.0),
        "compare: fit on t >= x_min (0 = smallest time)")(
        "confidence", po::value<double>()->default_value(0.95),
        "interval level, in (0, 1)")("band", po::value<std::string>()->default_value("loglog"),
                                     "survival: Greenwood band loglog (stays in [0,1]) or linear")(
        "resamples", po::value<long>()->default_value(100000),
        "bootstrap: resamples B (paper: 1e5)")("seed", po::value<std::uint64_t>()->default_value(1),
                                               "bootstrap: seed")(
        "mean-interval",
        po::value<std::string>()->default_value(
            analysis::to_string(analysis::MeanIntervalOptions{}.method)),
        "ensemble, campaign: interval of a group's censored log-normal mean, profile "
        "(likelihood ratio) or wald (delta method)")(
        "mean-min-arrested",
        po::value<long>()->default_value(analysis::MeanIntervalOptions{}.min_arrested),
        "ensemble, campaign: fewest arrests a group needs for that interval");
    fit.add_options()("mu-column", po::value<std::string>()->default_value("mu"),
                      "stress ratio column")(
        "tbar-column", po::value<std::string>()->default_value("tbar"),
        "mean arrest time column")("lo-column", po::value<std::string>()->default_value("tbar_lo"),
                                   "lower CI column (weights)")(
        "hi-column", po::value<std::string>()->default_value("tbar_hi"),
        "upper CI column (weights)")("group-column",
                                     po::value<std::string>()->default_value("mu_s"),
                                     "fit each value of this column separately, when present")(
        "unweighted",
        "ignore the CI columns")("residuals", po::value<std::string>()->default_value("relative"),
                                 "relative (ln model - ln tbar, default) or linear (model - tbar)")(
        "fix-t0", po::value<std::string>(),
        "hold t0 and fit mu_c, alpha, A: one value for every group, or GROUP=VALUE,... per "
        "group (e.g. 1=794,0.065=1190: the collapse times of flow_state.sh)")(
        "t0-range", po::value<std::string>(),
        "fit t0 within [LO, HI] (the collapse's bracket [t_peak, t_settle] of "
        "collapse_time.sh): LO:HI for every group, or GROUP=LO:HI,... per group; the profiles "
        "of mu_c and alpha minimise over t0 in it (campaign: one LO:HI)")(
        "side-errors", "weigh each residual by its interval's side facing the model (for "
                       "asymmetric intervals) instead of half the interval's length")(
        "fix-mu-c", po::value<std::string>(),
        "hold mu_c and fit alpha, t0, A: one value for every group, or GROUP=VALUE,... "
        "per group (e.g. 1=0.355,0.065=0.224); points at or above it are left out")(
        "ci-level", po::value<double>()->default_value(0.95), "level of tbar_lo/tbar_hi")(
        "pdg-scale", "with weights, widen the standard errors by sqrt(max(1, chi^2/dof)) and "
                     "the profile thresholds by max(1, chi^2/dof) (the PDG scale factor)")(
        "keep-all", "fit every point, also those past the divergence (--min-arrested-fraction)")(
        "min-arrested-fraction", po::value<double>()->default_value(0.5),
        "leave out points where fewer runs than this fraction arrested (0 = off); points "
        "above the ratio of the largest tbar are left out too")(
        "runs-column", po::value<std::string>()->default_value("n"), "runs per point")(
        "arrested-count-column", po::value<std::string>()->default_value("n_arrested"),
        "arrested runs per point");
    const analysis::CampaignSettings d;
    plan.add_options()("mu-s", po::value<double>(), "friction of the records to plan for")(
        "ratio-lo", po::value<double>()->default_value(d.ratio_lo), "first bracket, low end")(
        "ratio-hi", po::value<double>()->default_value(d.ratio_hi), "first bracket, high end")(
        "bracket-seeds", po::value<int>()->default_value(d.bracket_seeds), "seeds per bracket ratio")(
        "bracket-width", po::value<double>()->default_value(d.bracket_width),
        "bisect until the bracket is this narrow")(
        "bisect-width", po::value<double>()->default_value(d.bisect_width),
        "after an extension of b found no arrest, bisect (a, b) at the horizon reached while "
        "wider than this")(
        "design-seeds", po::value<int>()->default_value(d.design_seeds), "seeds per fit ratio")(
        "seeds-per-step", po::value<int>()->default_value(d.seeds_per_step),
        "seeds added per refinement")(
        "first-seed", po::value<std::uint64_t>()->default_value(d.first_seed),
        "seed of the first run at a new ratio (campaigns with first seeds far apart are "
        "independent replicates)")(
        "target-half-width", po::value<double>()->default_value(d.target_half_width),
        "stop when mu_c's interval is this narrow")(
        "max-runs", po::value<long>()->default_value(d.max_runs), "budget in runs")(
        "run-t-max", po::value<double>()->default_value(d.t_max),
        "t_max of the first runs (later runs: the longest t_max reached)")(
        "max-t-max", po::value<double>()->default_value(d.max_t_max),
        "no run is extended past this time")(
        "extend-factor", po::value<double>()->default_value(d.extend_factor),
        "extend censored runs to this multiple of their t_max")(
        "wald-interval", "mu_c's interval as z se instead of the profile likelihood");
    o.boundary.add_options()("x-column", po::value<std::string>()->default_value(""),
                             "the ratio (default 'ratio', else tau_a / p_a)")(
        "outcome-column", po::value<std::string>()->default_value(""),
        "0/1 outcome, 1 on the low side (default 'arrested')")(
        "outcome-at-most", po::value<double>(),
        "outcome = (outcome column <= X), e.g. --outcome-column log_slope --outcome-at-most -1")(
        "by-time", po::value<double>(),
        "outcome = arrested with t_c <= T (records; a run censored before T is an error)")(
        "group-columns", po::value<std::string>()->default_value("mu_s,N"),
        "fit each combination of these columns (those present) separately");
}

// --mean-interval and --mean-min-arrested, checked.
analysis::MeanIntervalOptions mean_interval_options(const po::variables_map& vm) {
    analysis::MeanIntervalOptions o;
    o.method = cli::parse_choice<analysis::MeanIntervalMethod>(
        "mean-interval", vm["mean-interval"].as<std::string>(),
        {{"wald", analysis::MeanIntervalMethod::wald},
         {"profile", analysis::MeanIntervalMethod::profile}});
    o.min_arrested = vm["mean-min-arrested"].as<long>();
    if (o.min_arrested < 1)
        throw ConfigError("--mean-min-arrested must be >= 1 (got " +
                          std::to_string(o.min_arrested) + ")");
    return o;
}

// --fix-mu-c and --fix-t0 (VALUE for every group or GROUP=VALUE,... per group) and --t0-range
// (LO:HI or GROUP=LO:HI,...). A number of such an option's text (form: its syntax, for the
// message).
double parse_held_number(const std::string& option, const std::string& text,
                         const std::string& whole, const std::string& form = "VALUE") {
    double v = 0;
    if (!cli::parse_number(text, v) || !std::isfinite(v))
        throw ConfigError(option + ": '" + text + "' is not a number (in '" + whole +
                          "'; expected " + form + " or GROUP=" + form + ",...)");
    return v;
}
// FORM for every group, or GROUP=FORM,...: one(text) or, per item, group(GROUP, text).
template <class One, class Group>
void parse_per_group(const std::string& option, const std::string& text, const std::string& form,
                     One one, Group group) {
    if (text.find('=') == std::string::npos) {
        one(text);
        return;
    }
    std::stringstream items(text);
    std::string item;
    std::set<double> seen;
    while (std::getline(items, item, ',')) {
        const auto eq = item.find('=');
        if (eq == std::string::npos)
            throw ConfigError(option + ": '" + item + "' is not GROUP=" + form + " (in '" + text + "')");
        const double key = parse_held_number(option, item.substr(0, eq), text, form);
        if (!seen.insert(key).second)
            throw ConfigError(option + ": group " + item.substr(0, eq) + " is given twice");
        group(key, item.substr(eq + 1));
    }
}
void parse_held(const std::string& option, const std::string& text,
                postprocess::HeldPerGroup& held) {
    parse_per_group(
        option, text, "VALUE",
        [&](const std::string& v) { held.all = parse_held_number(option, v, text); },
        [&](double key, const std::string& v) {
            held.per_group[key] = parse_held_number(option, v, text);
        });
}
// --t0-range LO:HI or GROUP=LO:HI,...: both ends into two maps with the same keys.
void parse_range(const std::string& option, const std::string& text,
                 postprocess::HeldPerGroup& low, postprocess::HeldPerGroup& high) {
    auto split = [&](const std::string& item) {
        const auto colon = item.find(':');
        if (colon == std::string::npos)
            throw ConfigError(option + ": '" + item + "' is not LO:HI (in '" + text + "')");
        const double lo = parse_held_number(option, item.substr(0, colon), text, "LO:HI");
        const double hi = parse_held_number(option, item.substr(colon + 1), text, "LO:HI");
        if (!(lo >= 0 && hi > lo))
            throw ConfigError(option + ": '" + item + "' needs 0 <= LO < HI (in '" + text + "')");
        return std::pair{lo, hi};
    };
    parse_per_group(
        option, text, "LO:HI",
        [&](const std::string& v) { std::tie(low.all, high.all) = split(v); },
        [&](double key, const std::string& v) {
            std::tie(low.per_group[key], high.per_group[key]) = split(v);
        });
}

// campaign: the next round of the adaptive campaign (a records file may have no rows yet).
postprocess::OutputTable campaign_table(const po::variables_map& vm, const std::string& file,
                                        double confidence, std::ostringstream& comment) {
    if (!vm.count("mu-s"))
        throw cli::UsageError("campaign needs --mu-s");
    analysis::CampaignSettings s;
    s.ratio_lo = vm["ratio-lo"].as<double>();
    s.ratio_hi = vm["ratio-hi"].as<double>();
    s.bracket_seeds = vm["bracket-seeds"].as<int>();
    s.bracket_width = vm["bracket-width"].as<double>();
    s.bisect_width = vm["bisect-width"].as<double>();
    s.design_seeds = vm["design-seeds"].as<int>();
    s.seeds_per_step = vm["seeds-per-step"].as<int>();
    s.first_seed = vm["first-seed"].as<std::uint64_t>();
    s.target_half_width = vm["target-half-width"].as<double>();
    s.max_runs = vm["max-runs"].as<long>();
    s.t_max = vm["run-t-max"].as<double>();
    s.extend_factor = vm["extend-factor"].as<double>();
    s.max_t_max = vm["max-t-max"].as<double>();
    s.profile_interval = !vm.count("wald-interval");
    s.side_errors = vm.count("side-errors") > 0;
    if (vm.count("fix-t0")) { // one value: the campaign is one friction
        const std::string text = vm["fix-t0"].as<std::string>();
        double t0 = 0;
        if (!cli::parse_number(text, t0))
            throw ConfigError("campaign: --fix-t0 takes one number (got '" + text + "')");
        s.fixed_t0 = t0;
    }
    if (vm.count("t0-range")) {
        postprocess::HeldPerGroup low, high;
        parse_range("--t0-range", vm["t0-range"].as<std::string>(), low, high);
        if (!low.all)
            throw ConfigError("campaign: --t0-range takes one LO:HI (the campaign is one friction)");
        s.t0_min = *low.all;
        s.t0_max = *high.all;
    }
    const analysis::MeanIntervalOptions mean = mean_interval_options(vm);
    s.mean_interval = mean.method;
    s.mean_min_arrested = mean.min_arrested;
    s.confidence = confidence;
    const auto problems = s.validate();
    if (!problems.empty())
        throw ConfigError("campaign: " + problems.front());
    std::string log;
    // A campaign starts from a records file with a header and no rows yet.
    cli::Table records;
    records.source = file;
    {
        std::ifstream in(file);
        if (!in)
            throw InputError(file + ": cannot be read");
        std::string line;
        int data_lines = 0;
        while (std::getline(in, line) && data_lines < 2)
            if (!line.empty() && line[0] != '#')
                ++data_lines;
        if (data_lines >= 2)
            records = load_table(file);
    }
    const auto table = postprocess::campaign_command(records, vm["mu-s"].as<double>(), s, log);
    std::fprintf(stderr, "postprocess: campaign: %s\n", log.c_str());
    comment << " mu_s=" << cli::format_number(vm["mu-s"].as<double>());
    if (s.fixed_t0)
        comment << " fix_t0=" << cli::format_number(*s.fixed_t0);
    if (vm.count("t0-range"))
        comment << " t0_range=" << cli::format_number(s.t0_min) << ":"
                << cli::format_number(s.t0_max);
    return table;
}

// boundary: a logistic boundary per group over every file's rows.
postprocess::OutputTable boundary_table(const po::variables_map& vm,
                                        const std::vector<std::string>& files, double confidence,
                                        std::ostringstream& comment) {
    postprocess::BoundaryColumns columns;
    columns.x = vm["x-column"].as<std::string>();
    columns.outcome = vm["outcome-column"].as<std::string>();
    if (vm.count("outcome-at-most")) {
        columns.at_most = vm["outcome-at-most"].as<double>();
        if (!std::isfinite(*columns.at_most))
            throw ConfigError("--outcome-at-most must be finite");
        comment << " outcome_at_most=" << cli::format_number(*columns.at_most);
    }
    if (vm.count("by-time")) {
        columns.by_time = vm["by-time"].as<double>();
        if (!(*columns.by_time > 0 && std::isfinite(*columns.by_time)))
            throw ConfigError("--by-time must be > 0 (got " +
                              cli::format_number(*columns.by_time) + ")");
        comment << " by_time=" << cli::format_number(*columns.by_time);
    }
    columns.groups.clear();
    std::stringstream items(vm["group-columns"].as<std::string>());
    std::string item;
    while (std::getline(items, item, ','))
        if (!item.empty())
            columns.groups.push_back(item);
    analysis::BoundaryOptions options;
    options.confidence = confidence;
    std::vector<cli::Table> tables;
    for (const auto& f : files)
        tables.push_back(load_table(f));
    return postprocess::boundary_command(tables, columns, options);
}

postprocess::OutputTable powerlaw_table(const po::variables_map& vm, const std::string& file,
                                        std::ostringstream& comment) {
    postprocess::PowerlawColumns columns;
    columns.mu = vm["mu-column"].as<std::string>();
    columns.tbar = vm["tbar-column"].as<std::string>();
    columns.lo = vm["lo-column"].as<std::string>();
    columns.hi = vm["hi-column"].as<std::string>();
    columns.group = vm["group-column"].as<std::string>();
    columns.use_intervals = !vm.count("unweighted");
    analysis::DivergenceOptions options;
    const std::string residuals = vm["residuals"].as<std::string>();
    options.residuals = cli::parse_choice<analysis::DivergenceResiduals>(
        "residuals", residuals,
        {{"relative", analysis::DivergenceResiduals::relative},
         {"linear", analysis::DivergenceResiduals::linear}});
    options.confidence = vm["ci-level"].as<double>();
    options.side_errors = vm.count("side-errors") > 0;
    columns.runs = vm["runs-column"].as<std::string>();
    columns.arrested = vm["arrested-count-column"].as<std::string>();
    postprocess::PowerlawScreen screen;
    screen.keep_all = vm.count("keep-all") > 0;
    screen.pdg_scale = vm.count("pdg-scale") > 0;
    if (vm.count("fix-mu-c"))
        parse_held("--fix-mu-c", vm["fix-mu-c"].as<std::string>(), screen.fixed_mu_c);
    if (vm.count("fix-t0"))
        parse_held("--fix-t0", vm["fix-t0"].as<std::string>(), screen.fixed_t0);
    if (vm.count("t0-range"))
        parse_range("--t0-range", vm["t0-range"].as<std::string>(), screen.t0_min, screen.t0_max);
    screen.options.min_arrested_fraction = vm["min-arrested-fraction"].as<double>();
    if (!(screen.options.min_arrested_fraction >= 0.0 &&
          screen.options.min_arrested_fraction <= 1.0))
        throw ConfigError("--min-arrested-fraction must be in [0, 1] (got " +
                          std::to_string(screen.options.min_arrested_fraction) + ")");
    const auto table = postprocess::powerlaw_command(load_table(file), columns, options, screen);
    comment << " residuals=" << residuals;
    for (const char* held : {"fix-mu-c", "fix-t0", "t0-range"})
        if (vm.count(held)) {
            std::string key(held);
            std::replace(key.begin(), key.end(), '-', '_');
            comment << " " << key << "=" << vm[held].as<std::string>();
        }
    if (options.side_errors)
        comment << " side_errors=1";
    if (screen.pdg_scale)
        comment << " pdg_scale=1";
    if (screen.keep_all)
        comment << " keep_all=1";
    else
        comment << " min_arrested_fraction=" << screen.options.min_arrested_fraction;
    return table;
}

// lognormal, compare, survival, bootstrap and ks: statistics of one sample (ks: two).
postprocess::OutputTable sample_table(const std::string& command, const po::variables_map& vm,
                                      const std::vector<std::string>& files,
                                      const postprocess::BootstrapSettings& boot,
                                      std::ostringstream& comment) {
    postprocess::OutputTable table;
    postprocess::SampleColumns columns;
    columns.time = vm["column"].as<std::string>();
    columns.arrested = vm["arrested-column"].as<std::string>();
    if (vm.count("t-max"))
        columns.t_max = vm["t-max"].as<double>();
    const auto s = postprocess::extract_sample(load_table(files[0]), columns);
    if (command == "ks") {
        const auto b = postprocess::extract_sample(load_table(files[1]), columns);
        table = postprocess::ks_command(s, b);
    } else if (command == "lognormal") {
        table = postprocess::lognormal_command(s);
    } else if (command == "compare") {
        table = postprocess::compare_command(s, vm["x-min"].as<double>());
    } else if (command == "survival") {
        analysis::SurvivalOptions options;
        options.confidence = boot.confidence;
        options.transform = cli::parse_choice<analysis::BandTransform>(
            "band", vm["band"].as<std::string>(),
            {{"loglog", analysis::BandTransform::log_log},
             {"linear", analysis::BandTransform::linear}});
        table = postprocess::survival_command(s, options);
    } else {
        table = postprocess::bootstrap_command(s, boot);
        comment << " resamples=" << boot.resamples << " seed=" << boot.seed;
    }
    return table;
}

int body(int argc, char** argv) {
    if (argc < 2)
        throw cli::UsageError("missing SUBCOMMAND (try --help)");
    const std::string command = argv[1];
    if (command == "--help" || command == "-h") {
        std::cout << kUsage;
        return cli::kExitOk;
    }
    if (command == "--version") {
        std::cout << "postprocess (flowarrest) " << kVersion << "\n";
        return cli::kExitOk;
    }
    const std::set<std::string> known{"lognormal", "compare",  "survival",
                                      "bootstrap", "ensemble", "powerlaw", "ks", "campaign",
                                      "boundary"};
    if (!known.count(command))
        throw cli::UsageError("unknown subcommand '" + command + "'");

    PostprocessOptions groups;
    add_options(groups);
    po::options_description hidden;
    hidden.add_options()("files", po::value<std::vector<std::string>>(), "input files");
    po::positional_options_description positional;
    positional.add("files", -1);
    po::options_description all;
    all.add(groups.common)
        .add(groups.sample)
        .add(groups.fit)
        .add(groups.plan)
        .add(groups.boundary)
        .add(hidden);
    po::variables_map vm;
    po::store(po::command_line_parser(argc - 1, argv + 1).options(all).positional(positional).run(),
              vm);
    po::notify(vm);
    if (vm.count("help")) {
        std::cout << kUsage << "\n" << groups.common << "\n" << groups.sample << "\n" << groups.fit
                  << "\n" << groups.plan << "\n" << groups.boundary;
        return cli::kExitOk;
    }
    std::vector<std::string> files = vm.count("files") ? vm["files"].as<std::vector<std::string>>()
                                                       : std::vector<std::string>{"-"};
    const double confidence = vm["confidence"].as<double>();
    if (!(confidence > 0.0 && confidence < 1.0))
        throw ConfigError("--confidence must be in (0, 1) (got " + std::to_string(confidence) +
                          ")");
    if (command == "campaign" && files.size() != 1)
        throw cli::UsageError("campaign reads one file of records (got " +
                              std::to_string(files.size()) + ")");
    if (command == "ks" && files.size() != 2)
        throw cli::UsageError("ks reads two files (got " + std::to_string(files.size()) + ")");
    if (command != "ensemble" && command != "boundary" && command != "ks" &&
        command != "campaign" && files.size() != 1)
        throw cli::UsageError(command + " reads one file (got " + std::to_string(files.size()) +
                              ")");

    std::ostringstream comment;
    comment << "postprocess " << kVersion << " " << command;
    postprocess::OutputTable table;
    postprocess::BootstrapSettings boot;
    boot.resamples = vm["resamples"].as<long>();
    boot.seed = vm["seed"].as<std::uint64_t>();
    boot.confidence = confidence;
    if (boot.resamples < 2)
        throw ConfigError("--resamples must be >= 2 (got " + std::to_string(boot.resamples) + ")");

    if (command == "campaign") {
        table = campaign_table(vm, files[0], confidence, comment);
    } else if (command == "ensemble") {
        const analysis::MeanIntervalOptions mean = mean_interval_options(vm);
        std::vector<cli::Table> tables;
        for (const auto& f : files)
            tables.push_back(load_table(f));
        table = postprocess::ensemble_command(tables, boot, mean);
        comment << " resamples=" << boot.resamples << " seed=" << boot.seed
                << " mean_interval=" << analysis::to_string(mean.method)
                << " mean_min_arrested=" << mean.min_arrested;
    } else if (command == "powerlaw") {
        table = powerlaw_table(vm, files[0], comment);
    } else if (command == "boundary") {
        table = boundary_table(vm, files, confidence, comment);
    } else {
        table = sample_table(command, vm, files, boot, comment);
    }
    const std::string text =
        vm.count("json") ? cli::render_json(table) : cli::render_tsv(table, comment.str());
    cli::write_output(vm["out"].as<std::string>(), text);
    return cli::kExitOk;
}

} // namespace

int main(int argc, char** argv) { return cli::run_main("postprocess", body, argc, argv); }

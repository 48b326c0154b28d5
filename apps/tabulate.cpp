// tabulate: mu_c, phi_c and alpha versus friction mu_s from postprocess's ensemble and
// powerlaw tables (files or stdin, in any order), as TSV, Markdown or LaTeX.
//   tabulate [--format tsv|markdown|latex] FILE...
#include "common/errors.hpp"

#include "apps/table_io.hpp"
#include "apps/cli.hpp"
#include "apps/output_table.hpp"
#include "common/version.hpp"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

namespace po = boost::program_options;
using namespace flowarrest;

namespace {

// One (mu_s, tau_a) group of the ensemble table.
struct Group {
    double tau_a = 0;
    double runs = 0, arrested = 0;
    double mu = 0;     // mean measured mu of the arrested runs
    double mu_all = 0; // mean measured mu of all runs (NaN in older tables)
    double phi = 0, phi_sd = 0; // of the arrested runs (phi_sd: population)
};

struct FrictionRow {
    bool has_fit = false;
    double mu_c = 0, mu_c_err = 0, alpha = 0, alpha_err = 0, t0 = 0;
    double mu_c_lo = std::nan(""), mu_c_hi = std::nan(""); // profile interval (NA: none)
    double alpha_lo = std::nan(""), alpha_hi = std::nan(""); // likewise
    bool errors_defined = false;
    long n_runs = 0, n_arrested = 0;
    std::vector<Group> groups;
};

// The bracket of mu_c from the outcomes alone (no model): the measured mu of the arrested
// runs at the largest ratio where at least half arrested by t_max, and the measured mu of all
// runs at the next larger ratio, where fewer did. NaN where there is no such group.
std::pair<double, double> bracket(std::vector<Group> groups) {
    const double nan = std::nan("");
    std::sort(groups.begin(), groups.end(),
              [](const Group& a, const Group& b) { return a.tau_a < b.tau_a; });
    auto mostly_arrested = [](const Group& g) { return g.arrested / g.runs >= 0.5; };
    long a = -1;
    for (std::size_t i = 0; i < groups.size(); ++i)
        if (mostly_arrested(groups[i]))
            a = static_cast<long>(i);
    if (a < 0)
        return {nan, nan};
    const double lo = groups[static_cast<std::size_t>(a)].mu;
    for (std::size_t i = static_cast<std::size_t>(a) + 1; i < groups.size(); ++i)
        if (!mostly_arrested(groups[i]))
            return {lo, groups[i].mu_all};
    return {lo, nan};
}

bool is_undefined(double v) { return cli::Table::missing(v); }

// Powerlaw rows give the fit, ensemble rows the groups; any number of files, in any order.
std::map<double, FrictionRow> read_rows(const std::vector<std::string>& files) {
    std::map<double, FrictionRow> rows;
    for (const auto& path : files) {
        const cli::Table t = cli::read_table_file(path);
        if (t.find("mu_c") >= 0) { // powerlaw output
            const auto& mu_s = t.column("mu_s");
            for (std::size_t i = 0; i < t.rows(); ++i) {
                FrictionRow& r = rows[mu_s[i]];
                // NA: the fit was not possible; fit_ok = 0: degenerate (mu_c or alpha on a
                // bound) or failed, so its numbers are not a result either.
                r.has_fit = !is_undefined(t.column("mu_c")[i]) &&
                            (t.find("fit_ok") < 0 || t.column("fit_ok")[i] == 1.0);
                r.mu_c = t.column("mu_c")[i];
                r.alpha = t.column("alpha")[i];
                r.t0 = t.column("t0")[i];
                r.mu_c_err = t.column("se_mu_c")[i];
                r.alpha_err = t.column("se_alpha")[i];
                r.errors_defined = !is_undefined(r.mu_c_err) && !is_undefined(r.alpha_err);
                if (t.find("mu_c_lo") >= 0 && t.find("mu_c_hi") >= 0) {
                    r.mu_c_lo = t.column("mu_c_lo")[i];
                    r.mu_c_hi = t.column("mu_c_hi")[i];
                }
                if (t.find("alpha_lo") >= 0 && t.find("alpha_hi") >= 0) {
                    r.alpha_lo = t.column("alpha_lo")[i];
                    r.alpha_hi = t.column("alpha_hi")[i];
                }
            }
        } else if (t.find("tau_a") >= 0 && t.find("n_arrested") >= 0) { // ensemble output
            const auto& mu_s = t.column("mu_s");
            for (std::size_t i = 0; i < t.rows(); ++i) {
                FrictionRow& r = rows[mu_s[i]];
                r.n_runs += static_cast<long>(t.column("n")[i]);
                const double arrested = t.column("n_arrested")[i];
                r.n_arrested += static_cast<long>(arrested);
                Group g;
                g.tau_a = t.column("tau_a")[i];
                g.runs = t.column("n")[i];
                g.arrested = arrested;
                g.mu = t.column("mu")[i];
                g.mu_all = t.find("mu_all") >= 0 ? t.column("mu_all")[i] : std::nan("");
                g.phi = t.column("phi")[i];
                g.phi_sd = t.column("phi_sd")[i];
                r.groups.push_back(g);
            }
        } else {
            throw InputError(path + ": neither an ensemble table (mu_s, tau_a, n_arrested, ...) nor a "
                                 "powerlaw table (mu_s, mu_c, ...)");
        }
    }
    return rows;
}

// The table's row of one friction (columns as in body()).
std::vector<cli::Field> table_row(double mu_s, const FrictionRow& r) {
    std::vector<cli::Field> row{mu_s};
    if (r.has_fit) {
        row.push_back(r.mu_c);
        row.push_back(r.errors_defined ? cli::Field{r.mu_c_err} : cli::Field{cli::Undefined{}});
    } else {
        row.push_back(cli::Undefined{});
        row.push_back(cli::Undefined{});
    }
    // phi_c: the group with arrests of the largest mean mu below mu_c.
    const Group* best = nullptr;
    for (const auto& g : r.groups)
        if (r.has_fit && g.mu < r.mu_c && g.arrested > 0 && !is_undefined(g.phi) &&
            (!best || g.mu > best->mu))
            best = &g;
    if (best) {
        row.push_back(best->phi);
        if (best->arrested >= 2 && !is_undefined(best->phi_sd))
            row.push_back(best->phi_sd / std::sqrt(best->arrested - 1.0)); // sd (population) -> se
        else
            row.push_back(cli::Undefined{});
    } else {
        row.push_back(cli::Undefined{});
        row.push_back(cli::Undefined{});
    }
    if (r.has_fit) {
        row.push_back(r.alpha);
        row.push_back(r.errors_defined ? cli::Field{r.alpha_err}
                                       : cli::Field{cli::Undefined{}});
        row.push_back(r.t0);
    } else {
        for (int k = 0; k < 3; ++k)
            row.push_back(cli::Undefined{});
    }
    row.push_back(r.n_runs);
    row.push_back(r.n_arrested);
    const auto [lo, hi] = bracket(r.groups);
    row.push_back(is_undefined(lo) ? cli::Field{cli::Undefined{}} : cli::Field{lo});
    row.push_back(is_undefined(hi) ? cli::Field{cli::Undefined{}} : cli::Field{hi});
    for (double v : {r.mu_c_lo, r.mu_c_hi, r.alpha_lo, r.alpha_hi})
        row.push_back(r.has_fit && !is_undefined(v) ? cli::Field{v} : cli::Field{cli::Undefined{}});
    return row;
}

int body(int argc, char** argv) {
    po::options_description options("Options");
    options.add_options()("help,h", "this help")("version", "print the version")(
        "format", po::value<std::string>()->default_value("tsv"), "tsv, markdown or latex")(
        "out,o", po::value<std::string>()->default_value("-"), "output file, - = stdout")(
        "files", po::value<std::vector<std::string>>(), "ensemble and powerlaw tables");
    po::positional_options_description positional;
    positional.add("files", -1);
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(options).positional(positional).run(),
              vm);
    po::notify(vm);
    if (vm.count("help")) {
        std::cout
            << "usage: tabulate [--format tsv|markdown|latex] FILE...\n"
               "One row per friction mu_s: mu_c and alpha (with errors) and t0 from powerlaw\n"
               "rows; phi_c = mean phi of the arrested runs at the largest stress ratio below\n"
               "mu_c (PRL), its error the standard error of that mean; runs and arrests from\n"
               "ensemble rows; mu_c_bracket_lo/hi: the model-free bracket of mu_c, the measured\n"
               "mu at the largest ratio where at least half the runs arrested by t_max and at\n"
               "the next larger one, where fewer did; mu_c_lo/hi: powerlaw's profile-likelihood\n"
               "interval of mu_c, alpha_lo/hi that of alpha (NA: no upper limit, or an older\n"
               "powerlaw table).\n\n"
            << options;
        return cli::kExitOk;
    }
    if (vm.count("version")) {
        std::cout << "tabulate (flowarrest) " << kVersion << "\n";
        return cli::kExitOk;
    }
    enum class Format { tsv, markdown, latex };
    const Format format = cli::parse_choice<Format>(
        "format", vm["format"].as<std::string>(),
        {{"tsv", Format::tsv}, {"markdown", Format::markdown}, {"latex", Format::latex}});
    const auto files = vm.count("files") ? vm["files"].as<std::vector<std::string>>()
                                         : std::vector<std::string>{"-"};

    const std::map<double, FrictionRow> rows = read_rows(files);

    cli::OutputTable out;
    out.columns = {"mu_s",      "mu_c",           "mu_c_err",       "phi_c",
                   "phi_c_err", "alpha",          "alpha_err",      "t0",
                   "n_runs",    "n_arrested",     "mu_c_bracket_lo", "mu_c_bracket_hi",
                   "mu_c_lo",   "mu_c_hi",        "alpha_lo",       "alpha_hi"};
    for (const auto& [mu_s, r] : rows)
        out.rows.push_back(table_row(mu_s, r));
    const std::string text = format == Format::tsv
                                 ? cli::render_tsv(out, std::string("tabulate ") + kVersion)
                             : format == Format::markdown ? cli::render_markdown(out)
                                                          : cli::render_latex(out);
    cli::write_output(vm["out"].as<std::string>(), text);
    return cli::kExitOk;
}

} // namespace

int main(int argc, char** argv) { return cli::run_main("tabulate", body, argc, argv); }

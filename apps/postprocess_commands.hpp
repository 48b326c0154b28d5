#pragma once
#include "analysis/campaign.hpp"
// The subcommands of postprocess as functions from parsed inputs to an output table, so that
// main stays a dispatcher. Each throws IoError for bad input (naming file and line) and
// NumericalError when a fit fails on the data it was given.
#include "analysis/boundary.hpp"
#include "analysis/divergence_fit.hpp"
#include "analysis/survival.hpp"
#include "apps/table_io.hpp"
#include "apps/output_table.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace flowarrest::postprocess {

using cli::Field;
using cli::OutputTable;
using cli::Undefined;

// A sample of arrest times with its censoring, taken from one table.
struct SampleColumns {
    std::string time;            // "" = t_c, else t, else the first column
    std::string arrested;        // "" = "arrested" when present (otherwise every run arrested)
    std::optional<double> t_max; // times >= t_max are censored at t_max
};
struct Sample {
    std::vector<double> t;
    std::vector<std::uint8_t> arrested;
};
Sample extract_sample(const cli::Table& table, const SampleColumns& columns);

OutputTable lognormal_command(const Sample& sample);
OutputTable compare_command(const Sample& sample, double x_min);
OutputTable survival_command(const Sample& sample, const analysis::SurvivalOptions& options);
// The adaptive campaign's next round (analysis::plan_campaign_step) from simulate's records
// at friction mu_s: one row per run to start or extend (ratio, tau_a, seed, t_max, extend).
// `log` receives one line: the phase, the bracket, mu_c with its half-width, and the reason.
OutputTable campaign_command(const cli::Table& records, double mu_s,
                             const analysis::CampaignSettings& settings, std::string& log);
// Two-sample KS of the arrest times of two samples (censored runs left out and counted).
OutputTable ks_command(const Sample& a, const Sample& b);
struct BootstrapSettings {
    long resamples = 100000;
    std::uint64_t seed = 1;
    double confidence = 0.95;
};
OutputTable bootstrap_command(const Sample& sample, const BootstrapSettings& settings);
// simulate's records grouped by (mu_s, tau_a).
// mean_interval: the interval of each group's censored log-normal mean (ln_mean_lo, _hi);
// its confidence is settings.confidence.
OutputTable ensemble_command(const std::vector<cli::Table>& tables,
                             const BootstrapSettings& settings,
                             const analysis::MeanIntervalOptions& mean_interval = {});
struct PowerlawColumns {
    std::string mu = "mu", tbar = "tbar", lo = "tbar_lo", hi = "tbar_hi", group = "mu_s";
    // Runs and arrested runs per point (ensemble's n, n_arrested), when present: the screen
    // for points past the divergence uses their ratio.
    std::string runs = "n", arrested = "n_arrested";
    bool use_intervals = true;
};
// A parameter held per group (key: the group column's value) or for every group (all).
struct HeldPerGroup {
    std::map<double, double> per_group;
    std::optional<double> all;
    bool any() const { return all || !per_group.empty(); }
};
struct PowerlawScreen {
    bool keep_all = false; // fit every point, past the divergence or not
    analysis::DivergenceScreenOptions options;
    // --fix-mu-c: mu_c held; the points at or above it are left out of that group's fit.
    HeldPerGroup fixed_mu_c;
    // --fix-t0: t0 held (the end of the collapse measured from the time series, say).
    HeldPerGroup fixed_t0;
    // --t0-range: t0 fitted within [t0_min, t0_max] (the measured collapse's bracket, say);
    // both maps have the same keys.
    HeldPerGroup t0_min, t0_max;
    // --pdg-scale: with weights, the profile thresholds times max(1, chi^2/dof) and the
    // standard errors times its root (the PDG scale factor; the campaign's intervals).
    bool pdg_scale = false;
};
// Points past the divergence are left out of each group's fit, with one line per point on
// stderr, and listed in the column 'excluded'.
OutputTable powerlaw_command(const cli::Table& table, const PowerlawColumns& columns,
                             const analysis::DivergenceOptions& options,
                             const PowerlawScreen& screen = {});

// Where a binary outcome changes with the stress ratio (analysis::fit_logistic_boundary), per
// group. The outcome of each row is 1 on the low-ratio side: by default the 0/1 column
// 'arrested'; with by_time, arrested with t_c <= T (a row censored before T is an error: its
// outcome at T is unknown); with at_most, outcome_column <= X (flow_state.sh's log_slope <= -1:
// still decelerating). A group whose fit fails gets its status (NA numbers) and a line on
// stderr, as in powerlaw: a pipeline's table says which groups have no boundary.
struct BoundaryColumns {
    std::string x;                 // "" = 'ratio' when present, else tau_a / p_a (records)
    std::string outcome;           // "" = 'arrested'
    std::optional<double> at_most; // outcome = (outcome column <= at_most)
    std::optional<double> by_time; // outcome = arrested with t_c <= by_time
    std::vector<std::string> groups{"mu_s", "N"}; // those present
};
OutputTable boundary_command(const std::vector<cli::Table>& tables,
                             const BoundaryColumns& columns,
                             const analysis::BoundaryOptions& options);

} // namespace flowarrest::postprocess

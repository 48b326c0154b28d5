#include "apps/postprocess_commands.hpp"

#include "common/errors.hpp"

#include "analysis/bootstrap.hpp"
#include "analysis/gsl_support.hpp"
#include "analysis/lognormal.hpp"
#include "analysis/model_comparison.hpp"
#include "analysis/two_sample.hpp"
#include "apps/cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace flowarrest::postprocess {

using analysis::FitStatus;

namespace {

std::string line_of(const cli::Table& t, std::size_t row) {
    return t.source + ":" + std::to_string(t.lines[row]);
}

Field number_or_undefined(bool defined, double v) {
    return defined ? Field{v} : Field{Undefined{}};
}

} // namespace

Sample extract_sample(const cli::Table& table, const SampleColumns& columns) {
    std::string time = columns.time;
    if (time.empty())
        time = table.find("t_c") >= 0 ? "t_c" : table.find("t") >= 0 ? "t" : table.columns[0];
    const auto& t = table.column(time);
    const std::string arrested_name = columns.arrested.empty()
                                          ? (table.find("arrested") >= 0 ? "arrested" : "")
                                          : columns.arrested;
    const std::vector<double>* flags =
        arrested_name.empty() ? nullptr : &table.column(arrested_name);
    const bool has_t_max_column = table.find("t_max") >= 0;
    Sample s;
    for (std::size_t i = 0; i < table.rows(); ++i) {
        bool arrested = true;
        if (flags) {
            const double f = (*flags)[i];
            if (f != 0.0 && f != 1.0)
                throw InputError(line_of(table, i) + ": column '" + arrested_name +
                              "' must be 0 or 1 (got " + cli::format_number(f) + ")");
            arrested = f == 1.0;
        }
        double v = t[i];
        // A censored run is censored at the time it reached (simulate's t_c column: t_max,
        // or earlier for a runaway flow); without a usable time, at its t_max.
        if (!arrested && has_t_max_column && !(v > 0.0 && v <= table.column("t_max")[i]))
            v = table.column("t_max")[i];
        if (columns.t_max && v >= *columns.t_max) {
            v = *columns.t_max;
            arrested = false;
        }
        if (cli::Table::missing(v))
            throw InputError(line_of(table, i) + ": column '" + time + "': missing value (NA)");
        if (!(v > 0.0))
            throw InputError(line_of(table, i) + ": column '" + time +
                          "': arrest times must be > 0 (got " + cli::format_number(v) + ")");
        s.t.push_back(v);
        s.arrested.push_back(arrested ? 1 : 0);
    }
    return s;
}

OutputTable lognormal_command(const Sample& sample) {
    const auto fit = analysis::fit_lognormal_censored(sample.t, sample.arrested);
    if (!fit.ok())
        throw NumericalError(std::string("lognormal fit: ") + fit.message);
    OutputTable out;
    out.columns = {"n",         "n_arrested",     "m",   "s",    "se_m",     "se_s",
                   "cov_ms",    "log_likelihood", "aic", "mean", "variance", "median",
                   "iterations"};
    out.rows.push_back({fit.n, fit.n_arrested, fit.m, fit.s, fit.se_m, fit.se_s, fit.cov_ms,
                        fit.log_likelihood, fit.aic, fit.mean, fit.variance, fit.median,
                        static_cast<long>(fit.iterations)});
    return out;
}

OutputTable compare_command(const Sample& sample, double x_min) {
    const auto c = analysis::compare_heavy_tailed(sample.t, sample.arrested, x_min);
    if (!c.ok())
        throw NumericalError(std::string("model comparison: ") + c.message);
    OutputTable out;
    out.columns = {"law",
                   "x_min",
                   "n",
                   "param1",
                   "value1",
                   "param2",
                   "value2",
                   "log_likelihood",
                   "aic",
                   "R_lognormal_vs_law",
                   "normalized_R",
                   "p_value",
                   "status"};
    for (const auto& f : c.fits) {
        std::vector<Field> row{f.name, c.x_min, c.n_used};
        for (std::size_t k = 0; k < 2; ++k) {
            if (f.ok() && k < f.params.size()) {
                row.push_back(f.param_names[k]);
                row.push_back(f.params[k]);
            } else {
                row.push_back(std::string("-"));
                row.push_back(Undefined{});
            }
        }
        row.push_back(number_or_undefined(f.ok(), f.log_likelihood));
        row.push_back(number_or_undefined(f.ok(), f.aic));
        const analysis::LikelihoodRatio* r = nullptr;
        for (const auto& q : c.ratios)
            if (q.alternative == f.name)
                r = &q;
        row.push_back(number_or_undefined(r != nullptr, r ? r->ratio : 0.0));
        row.push_back(number_or_undefined(r != nullptr, r ? r->normalized_ratio : 0.0));
        row.push_back(number_or_undefined(r != nullptr, r ? r->p_value : 0.0));
        row.push_back(f.ok() ? std::string("ok") : std::string(to_string(f.status)));
        out.rows.push_back(std::move(row));
    }
    return out;
}

OutputTable campaign_command(const cli::Table& records, double mu_s,
                             const analysis::CampaignSettings& settings, std::string& log) {
    std::vector<analysis::CampaignRun> runs;
    if (records.rows() > 0) {
        const auto& friction = records.column("mu_s");
        const auto& tau = records.column("tau_a");
        const auto& p = records.column("p_a");
        const auto& seed = records.column("seed");
        const auto& arrested = records.column("arrested");
        const auto& t_c = records.column("t_c");
        const auto& t_max = records.column("t_max");
        const auto& mu = records.column("mu");
        for (std::size_t k = 0; k < records.rows(); ++k) {
            if (friction[k] != mu_s)
                continue;
            if (!(p[k] > 0) || !(t_c[k] > 0) || !(seed[k] >= 0))
                throw InputError(records.source + ": line " + std::to_string(records.lines[k]) +
                                 ": p_a, t_c must be > 0 and the seed >= 0");
            runs.push_back({tau[k] / p[k], static_cast<std::uint64_t>(seed[k]), arrested[k] != 0,
                            t_c[k], t_max[k], mu[k]});
        }
    }
    const analysis::CampaignStep step = analysis::plan_campaign_step(runs, settings);
    std::ostringstream line;
    line << "phase " << analysis::to_string(step.phase) << ", " << runs.size() << " runs";
    if (step.bracket_lo > 0 && step.bracket_hi > 0)
        line << ", bracket [" << step.bracket_lo << ", " << step.bracket_hi << "]";
    if (step.half_width >= 0)
        line << ", mu_c = " << step.fit.mu_c << " [" << step.low << ", " << step.high << "]";
    line << ": " << step.reason;
    log = line.str();
    OutputTable out;
    out.columns = {"ratio", "seed", "t_max", "extend"};
    for (const auto& q : step.requests)
        out.rows.push_back({q.ratio, static_cast<long>(q.seed), q.t_max, q.extend ? 1L : 0L});
    return out;
}

OutputTable ks_command(const Sample& a, const Sample& b) {
    auto arrested_times = [](const Sample& s) {
        std::vector<double> t;
        for (std::size_t k = 0; k < s.t.size(); ++k)
            if (s.arrested.empty() || s.arrested[k])
                t.push_back(s.t[k]);
        return t;
    };
    const std::vector<double> ta = arrested_times(a), tb = arrested_times(b);
    const auto r = analysis::ks_two_sample(ta, tb);
    if (!r.ok())
        throw NumericalError("ks: " + r.message + " (arrested runs: " +
                             std::to_string(ta.size()) + " and " + std::to_string(tb.size()) +
                             ")");
    OutputTable out;
    out.columns = {"n_a", "n_b", "censored_a", "censored_b", "statistic", "p_value"};
    out.rows.push_back({static_cast<long>(ta.size()), static_cast<long>(tb.size()),
                        static_cast<long>(a.t.size() - ta.size()),
                        static_cast<long>(b.t.size() - tb.size()), r.statistic, r.p_value});
    return out;
}

OutputTable survival_command(const Sample& sample, const analysis::SurvivalOptions& options) {
    const auto curve = analysis::kaplan_meier(sample.t, sample.arrested, options);
    if (!curve.ok())
        throw NumericalError(std::string("survival: ") + curve.message);
    OutputTable out;
    out.columns = {"t", "at_risk", "arrested", "survival", "std_error", "lower", "upper"};
    for (std::size_t k = 0; k < curve.t.size(); ++k)
        out.rows.push_back({curve.t[k], curve.at_risk[k], curve.arrested[k], curve.survival[k],
                            curve.std_error[k], curve.lower[k], curve.upper[k]});
    return out;
}

OutputTable bootstrap_command(const Sample& sample, const BootstrapSettings& settings) {
    std::vector<double> arrested;
    for (std::size_t i = 0; i < sample.t.size(); ++i)
        if (sample.arrested[i])
            arrested.push_back(sample.t[i]);
    if (arrested.empty())
        throw NumericalError("bootstrap: no arrested runs in the sample");
    analysis::BootstrapOptions options;
    options.resamples = settings.resamples;
    options.seed = settings.seed;
    options.confidence = settings.confidence;
    const auto r = analysis::bootstrap_mean_and_delta(arrested, options);
    if (!r.ok())
        throw NumericalError("bootstrap: " + r.message);
    OutputTable out;
    out.columns = {"statistic",       "estimate", "standard_error", "percentile_low",
                   "percentile_high", "bca_low",  "bca_high",       "n",
                   "resamples",       "seed",     "confidence"};
    for (const auto& [name, iv] : {std::pair{"mean", r.mean}, std::pair{"delta", r.delta}})
        out.rows.push_back({std::string(name), iv.estimate, iv.standard_error, iv.percentile_low,
                            iv.percentile_high, iv.bca_low, iv.bca_high, r.n, r.resamples,
                            static_cast<long>(settings.seed), settings.confidence});
    return out;
}

OutputTable ensemble_command(const std::vector<cli::Table>& tables,
                             const BootstrapSettings& settings,
                             const analysis::MeanIntervalOptions& mean_interval) {
    struct Group {
        std::vector<double> t, mu, phi_arrested;
        std::vector<std::uint8_t> arrested;
    };
    std::map<std::pair<double, double>, Group> groups;
    for (const auto& table : tables) {
        const auto sample = extract_sample(table, {});
        const auto& mu_s = table.column("mu_s");
        const auto& tau_a = table.column("tau_a");
        const auto& mu = table.column("mu");
        const auto& phi = table.column("phi");
        for (std::size_t i = 0; i < table.rows(); ++i) {
            Group& g = groups[{mu_s[i], tau_a[i]}];
            g.t.push_back(sample.t[i]);
            g.arrested.push_back(sample.arrested[i]);
            g.mu.push_back(mu[i]);
            if (sample.arrested[i])
                g.phi_arrested.push_back(phi[i]);
        }
    }
    OutputTable out;
    out.columns = {"mu_s",   "tau_a",   "mu",      "n",       "n_arrested", "m",         "s",
                   "tbar",   "tbar_lo", "tbar_hi", "delta",   "delta_lo",   "delta_hi",  "phi",
                   "phi_sd", "status",  "mu_all",  "ln_mean", "ln_mean_lo", "ln_mean_hi"};
    analysis::BootstrapOptions options;
    options.resamples = settings.resamples;
    options.seed = settings.seed;
    options.confidence = settings.confidence;
    for (const auto& [key, g] : groups) {
        // The group's mu is that of its arrested states (the PRL's Fig. 3 values): a run
        // still flowing at its end has a mu that keeps changing (runaway flow under PK2
        // control) and says where the group is not. mu_all averages every run.
        double mu_all = 0.0, mu_arrested = 0.0;
        std::vector<double> arrested_t;
        for (std::size_t i = 0; i < g.t.size(); ++i) {
            mu_all += g.mu[i];
            if (g.arrested[i]) {
                arrested_t.push_back(g.t[i]);
                mu_arrested += g.mu[i];
            }
        }
        mu_all /= static_cast<double>(g.mu.size());
        const auto fit = analysis::fit_lognormal_censored(g.t, g.arrested);
        const double mu_mean =
            arrested_t.empty() ? 0.0 : mu_arrested / static_cast<double>(arrested_t.size());
        std::vector<Field> row;
        row.push_back(key.first);
        row.push_back(key.second);
        row.push_back(number_or_undefined(!arrested_t.empty(), mu_mean));
        row.push_back(static_cast<long>(g.t.size()));
        row.push_back(static_cast<long>(arrested_t.size()));
        row.push_back(number_or_undefined(fit.ok(), fit.m));
        row.push_back(number_or_undefined(fit.ok(), fit.s));
        std::string status = fit.ok() ? "ok" : std::string("lognormal ") + to_string(fit.status);
        if (!arrested_t.empty()) {
            const auto b = analysis::bootstrap_mean_and_delta(arrested_t, options);
            // One arrest has no spread: its interval is undefined, not of zero width.
            const bool spread = arrested_t.size() >= 2;
            for (const auto* iv : {&b.mean, &b.delta}) {
                row.push_back(iv->estimate);
                row.push_back(number_or_undefined(spread, iv->bca_low));
                row.push_back(number_or_undefined(spread, iv->bca_high));
            }
            // Mean and (population) standard deviation of phi over the arrested runs.
            double phi = 0.0, phi_sq = 0.0;
            for (double v : g.phi_arrested)
                phi += v;
            phi /= static_cast<double>(g.phi_arrested.size());
            for (double v : g.phi_arrested)
                phi_sq += (v - phi) * (v - phi);
            row.push_back(phi);
            row.push_back(std::sqrt(phi_sq / static_cast<double>(g.phi_arrested.size())));
        } else {
            for (int k = 0; k < 8; ++k)
                row.push_back(Undefined{});
            status = "no arrests";
        }
        row.push_back(status);
        row.push_back(mu_all);
        // The censored log-normal's mean: powerlaw --tbar-column ln_mean fits it instead of
        // the arrested-only tbar, which censoring biases low near mu_c.
        analysis::MeanIntervalOptions interval = mean_interval;
        interval.confidence = settings.confidence;
        const auto ln_mean = analysis::lognormal_mean_interval(g.t, g.arrested, fit, interval);
        // The estimate stands whenever the fit does; limits only where the interval exists
        // (a profile open above, or fewer arrests than --mean-min-arrested: NA).
        row.push_back(number_or_undefined(fit.ok(), fit.mean));
        row.push_back(number_or_undefined(ln_mean.ok, ln_mean.low));
        row.push_back(number_or_undefined(ln_mean.ok, ln_mean.high));
        out.rows.push_back(std::move(row));
    }
    return out;
}

OutputTable powerlaw_command(const cli::Table& table, const PowerlawColumns& columns,
                             const analysis::DivergenceOptions& options,
                             const PowerlawScreen& screen) {
    const auto& mu = table.column(columns.mu);
    const auto& tbar = table.column(columns.tbar);
    const bool intervals =
        columns.use_intervals && table.find(columns.lo) >= 0 && table.find(columns.hi) >= 0;
    const bool grouped = table.find(columns.group) >= 0;
    // Rows with a missing (NA) value, such as an ensemble group without arrests, are skipped.
    // Their number is reported on stderr (stdout carries data only).
    std::map<double, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < table.rows(); ++i) {
        bool missing = cli::Table::missing(mu[i]) || cli::Table::missing(tbar[i]);
        if (intervals)
            missing = missing || cli::Table::missing(table.column(columns.lo)[i]) ||
                      cli::Table::missing(table.column(columns.hi)[i]);
        if (!missing)
            groups[grouped ? table.column(columns.group)[i] : 0.0].push_back(i);
    }
    std::size_t used = 0;
    for (const auto& [key, rows] : groups)
        used += rows.size();
    if (used < table.rows())
        std::fprintf(stderr, "postprocess: powerlaw: skipped %zu of %zu rows with NA\n",
                     table.rows() - used, table.rows());
    if (groups.empty())
        throw InputError(table.source + ": no row with every column needed by powerlaw");
    // A mean arrest time must be a positive number: anything else is bad data, named by line.
    for (const auto& [key, rows] : groups)
        for (std::size_t i : rows)
            if (!(tbar[i] > 0.0) || !std::isfinite(tbar[i]))
                throw InputError(line_of(table, i) + ": column '" + columns.tbar +
                                 "' must be > 0 (got " + cli::format_number(tbar[i]) + ")");
    OutputTable out;
    if (grouped)
        out.columns.push_back(columns.group);
    for (const char* c :
         {"n", "mu_c", "se_mu_c", "alpha", "se_alpha", "t0", "se_t0", "A", "se_A", "chi2",
          "reduced_chi2", "dof", "residuals", "weighted", "status", "message", "excluded",
          "fit_ok", "mu_c_lo", "mu_c_hi", "alpha_lo", "alpha_hi"})
        out.columns.push_back(c);
    const bool counts = table.find(columns.runs) >= 0 && table.find(columns.arrested) >= 0;
    if (screen.fixed_t0.any() && screen.t0_min.any())
        throw ConfigError("--fix-t0 and --t0-range: t0 is either held or fitted in a range");
    for (const auto* held : {&screen.fixed_mu_c, &screen.fixed_t0, &screen.t0_min})
        for (const auto& [key, value] : held->per_group)
            if (!groups.count(key))
                throw InputError(table.source + ": " +
                                 (held == &screen.fixed_mu_c ? "--fix-mu-c"
                                  : held == &screen.fixed_t0 ? "--fix-t0"
                                                             : "--t0-range") +
                                 " names " + columns.group + " = " + cli::format_number(key) +
                                 ", which is not in the table");
    // The held value of this group, or why there is none.
    auto held_value = [&](const HeldPerGroup& held, const char* option, double key) {
        const auto it = held.per_group.find(key);
        if (it == held.per_group.end() && !held.all)
            throw ConfigError(std::string(option) + " gives no value for " + columns.group +
                              " = " + cli::format_number(key));
        return it != held.per_group.end() ? it->second : *held.all;
    };
    for (const auto& [key, all_rows] : groups) {
        std::vector<std::size_t> rows = all_rows;
        std::string excluded = "none";
        analysis::DivergenceOptions group_options = options;
        if (screen.fixed_mu_c.any()) {
            group_options.fix_mu_c = true;
            group_options.mu_c_value = held_value(screen.fixed_mu_c, "--fix-mu-c", key);
        }
        if (screen.fixed_t0.any()) {
            group_options.fix_t0 = true;
            group_options.t0_value = held_value(screen.fixed_t0, "--fix-t0", key);
        }
        if (screen.t0_min.any()) {
            group_options.t0_min = held_value(screen.t0_min, "--t0-range", key);
            group_options.t0_max = held_value(screen.t0_max, "--t0-range", key);
        }
        auto leave_out = [&](double m_out, const std::string& reason) {
            std::fprintf(stderr,
                         "postprocess: powerlaw: %s%s%.6g: left out mu = %.6g: %s "
                         "(--keep-all fits it)\n",
                         grouped ? columns.group.c_str() : "", grouped ? " = " : "",
                         grouped ? key : 0.0, m_out, reason.c_str());
            char text[32];
            std::snprintf(text, sizeof text, "%.6g", m_out);
            excluded = (excluded == "none" ? std::string() : excluded + ",") + text;
        };
        if (!screen.keep_all) {
            std::vector<double> m_all, y_all, fraction;
            for (std::size_t i : all_rows) {
                m_all.push_back(mu[i]);
                y_all.push_back(tbar[i]);
                if (counts) {
                    const double runs = table.column(columns.runs)[i];
                    const double arrested = table.column(columns.arrested)[i];
                    fraction.push_back(runs > 0 && !cli::Table::missing(arrested)
                                           ? arrested / runs
                                           : 0.0);
                }
            }
            const auto s = analysis::screen_past_divergence(m_all, y_all, fraction, screen.options);
            rows.clear();
            for (std::size_t k : s.kept)
                rows.push_back(all_rows[k]);
            for (std::size_t k = 0; k < s.excluded.size(); ++k)
                leave_out(m_all[s.excluded[k]], s.reasons[k]);
        }
        // A point at or above a held mu_c lies past the divergence by definition (even with
        // --keep-all: the model is not defined there).
        if (group_options.fix_mu_c) {
            std::vector<std::size_t> below;
            for (std::size_t i : rows) {
                if (mu[i] < group_options.mu_c_value)
                    below.push_back(i);
                else
                    leave_out(mu[i], "at or above the fixed mu_c " +
                                         cli::format_number(group_options.mu_c_value));
            }
            rows = std::move(below);
        }
        std::vector<double> m, y, lo, hi;
        for (std::size_t i : rows) {
            m.push_back(mu[i]);
            y.push_back(tbar[i]);
            if (intervals) {
                lo.push_back(table.column(columns.lo)[i]);
                hi.push_back(table.column(columns.hi)[i]);
            }
        }
        const auto fit = analysis::fit_divergence(m, y, lo, hi, group_options);
        std::vector<Field> row;
        if (grouped)
            row.push_back(key);
        if (fit.status == FitStatus::invalid_input) {
            // A group the fit cannot use (too few points, all mu equal): a row that says so,
            // so that the other frictions of a pipeline still come through.
            row.push_back(static_cast<long>(m.size()));
            for (int k = 0; k < 11; ++k)
                row.push_back(Undefined{});
            row.insert(row.end(),
                       {std::string(to_string(fit.residuals)), static_cast<long>(fit.weighted),
                        std::string(to_string(fit.status)), fit.message, excluded, 0L,
                        Undefined{}, Undefined{}, Undefined{}, Undefined{}});
            out.rows.push_back(std::move(row));
            continue;
        }
        // The profile-likelihood interval of mu_c at the fit's level: chi^2 + z^2 with
        // absolute weights, z^2 chi^2/dof without (the errors' scale is then unknown, as for
        // the standard errors). No upper limit: NA.
        // alpha's likewise (with mu_c held when it is): no lower limit above 0 gives 0.
        analysis::MuCProfile profile;
        analysis::AlphaProfile alpha_profile;
        // With --pdg-scale and weights, chi^2/dof above 1 widens both (the PDG scale factor).
        const double scale = !fit.weighted          ? fit.reduced_chi2
                             : screen.pdg_scale && fit.dof > 0 ? std::max(1.0, fit.reduced_chi2)
                                                              : 1.0;
        if (fit.ok() && fit.dof > 0) {
            const double z = analysis::detail::normal_quantile(0.5 + 0.5 * options.confidence);
            const double delta = z * z * scale;
            if (delta > 0 && !group_options.fix_mu_c)
                profile = analysis::profile_mu_c(m, y, lo, hi, fit, delta, group_options);
            if (delta > 0 && !(group_options.fix_mu_c && group_options.fix_t0))
                alpha_profile = analysis::profile_alpha(m, y, lo, hi, fit, delta, group_options);
        }
        const bool se = fit.std_errors_defined;
        const double se_scale = fit.weighted ? std::sqrt(scale) : 1.0; // unweighted: in se
        row.insert(row.end(),
                   {static_cast<long>(m.size()), fit.mu_c,
                    number_or_undefined(se && !group_options.fix_mu_c, se_scale * fit.se_mu_c),
                    fit.alpha, number_or_undefined(se, se_scale * fit.se_alpha), fit.t0,
                    number_or_undefined(se && !group_options.fix_t0, se_scale * fit.se_t0), fit.A,
                    number_or_undefined(se, se_scale * fit.se_A), fit.chi2,
                    number_or_undefined(fit.dof > 0, fit.reduced_chi2), static_cast<long>(fit.dof),
                    std::string(to_string(fit.residuals)), static_cast<long>(fit.weighted),
                    std::string(to_string(fit.status)), fit.message, excluded,
                    static_cast<long>(fit.ok()), number_or_undefined(profile.ok(), profile.low),
                    number_or_undefined(profile.ok() && !profile.high_open, profile.high),
                    number_or_undefined(alpha_profile.ok(), alpha_profile.low),
                    number_or_undefined(alpha_profile.ok() && !alpha_profile.high_open,
                                        alpha_profile.high)});
        out.rows.push_back(std::move(row));
    }
    return out;
}

OutputTable boundary_command(const std::vector<cli::Table>& tables,
                             const BoundaryColumns& columns,
                             const analysis::BoundaryOptions& options) {
    if (columns.at_most && columns.by_time)
        throw ConfigError("boundary: the outcome comes from --outcome-at-most or --by-time, not both");
    std::vector<std::string> groups;
    struct Group {
        std::vector<double> x;
        std::vector<std::uint8_t> y;
        long censored_early = 0; // runs censored before by_time: outcome unknown
        std::string first_early; // the first such run's file and line
    };
    std::map<std::vector<double>, Group> fits;
    for (const auto& table : tables) {
        // The group columns are those of the first table that has them; every table must agree.
        std::vector<std::string> present;
        for (const auto& g : columns.groups)
            if (table.find(g) >= 0)
                present.push_back(g);
        if (&table == &tables.front())
            groups = present;
        else if (present != groups)
            throw InputError(table.source + ": has other group columns than " +
                             tables.front().source);
        std::vector<double> x;
        if (!columns.x.empty()) {
            x = table.column(columns.x);
        } else if (table.find("ratio") >= 0) {
            x = table.column("ratio");
        } else {
            const auto& tau = table.column("tau_a");
            const auto& p = table.column("p_a");
            for (std::size_t i = 0; i < table.rows(); ++i)
                x.push_back(tau[i] / p[i]);
        }
        const std::string outcome_name = columns.outcome.empty() ? "arrested" : columns.outcome;
        const auto& outcome = table.column(outcome_name);
        const std::vector<double>* t_c = columns.by_time ? &table.column("t_c") : nullptr;
        const std::vector<double>* t_max = columns.by_time ? &table.column("t_max") : nullptr;
        for (std::size_t i = 0; i < table.rows(); ++i) {
            const double v = outcome[i];
            if (!std::isfinite(x[i]) || cli::Table::missing(v))
                throw InputError(line_of(table, i) + ": the ratio or '" + outcome_name +
                                 "' is missing");
            std::vector<double> key;
            for (const auto& g : groups) {
                key.push_back(table.column(g)[i]);
                if (cli::Table::missing(key.back())) // NaN keys would break the map's order
                    throw InputError(line_of(table, i) + ": the group column '" + g +
                                     "' is missing");
            }
            Group& group = fits[key];
            std::uint8_t y = 0;
            if (columns.at_most) {
                y = v <= *columns.at_most ? 1 : 0;
            } else {
                if (v != 0.0 && v != 1.0)
                    throw InputError(line_of(table, i) + ": '" + outcome_name +
                                     "' must be 0 or 1 (got " + cli::format_number(v) +
                                     "; --outcome-at-most X reads a number against X)");
                y = v == 1.0 ? 1 : 0;
                if (columns.by_time) {
                    if (!y && (*t_max)[i] < *columns.by_time) {
                        if (group.censored_early++ == 0)
                            group.first_early = line_of(table, i);
                        continue;
                    }
                    y = y && (*t_c)[i] <= *columns.by_time ? 1 : 0;
                }
            }
            group.x.push_back(x[i]);
            group.y.push_back(y);
        }
    }
    OutputTable out;
    out.columns = groups;
    for (const char* c : {"n", "n_low_side", "x50", "x50_lo", "x50_hi", "width", "width_lo",
                          "width_hi", "status"})
        out.columns.push_back(c);
    for (const auto& [key, g] : fits) {
        analysis::BoundaryFit f;
        if (g.censored_early > 0) { // the group's outcome at by_time is not known
            f.message = std::to_string(g.censored_early) + " runs censored before --by-time " +
                        cli::format_number(*columns.by_time) + " (the first " + g.first_early +
                        "): their outcome then is unknown (extend them, or choose a smaller T)";
            f.n = static_cast<long>(g.x.size()) + g.censored_early;
            f.n_low_side = static_cast<long>(std::count(g.y.begin(), g.y.end(), 1));
        } else {
            f = analysis::fit_logistic_boundary(g.x, g.y, options);
        }
        std::vector<Field> row(key.begin(), key.end());
        row.push_back(f.n);
        row.push_back(f.n_low_side);
        row.push_back(number_or_undefined(f.ok(), f.x50));
        row.push_back(number_or_undefined(f.ok() && !f.x50_low_open, f.x50_low));
        row.push_back(number_or_undefined(f.ok() && !f.x50_high_open, f.x50_high));
        row.push_back(number_or_undefined(f.ok(), f.width));
        row.push_back(number_or_undefined(f.ok() && !f.width_low_open, f.width_low));
        row.push_back(number_or_undefined(f.ok() && !f.width_high_open, f.width_high));
        row.push_back(std::string(to_string(f.status)));
        out.rows.push_back(std::move(row));
        if (!f.message.empty()) {
            std::string where;
            for (std::size_t k = 0; k < groups.size(); ++k)
                where += (k ? " " : "") + groups[k] + "=" + cli::format_number(key[k]);
            std::fprintf(stderr, "postprocess: boundary: %s%s%s\n", where.c_str(),
                         where.empty() ? "" : ": ", f.message.c_str());
        }
    }
    return out;
}

} // namespace flowarrest::postprocess

// postprocess as a user runs it: exit codes, one-line errors, no partial output, the
// ensemble | powerlaw pipe.
#include "support/cli.hpp"
#include "support/tsv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>
#include <string>
#include <vector>

namespace {

using flowarrest::testing::tab_fields;

namespace fs = std::filesystem;

using flowarrest::testing::CommandResult;

using flowarrest::testing::slurp;

class PostprocessCli : public flowarrest::testing::ScratchDirTest {
  protected:
    CommandResult run(const std::string& args, const std::string& stdin_text = "") {
        return flowarrest::testing::run_shell(std::string(POSTPROCESS_BIN) + " " + args, dir_,
                                              &stdin_text);
    }
};

// The column line of simulate's records.
const std::string kRecordHeader =
    "mu_s\ttau_a\tp_a\tN\tseed\tarrested\tt_c\tt_max\tmu\tphi\tZ\tsteps\twall_s\n";

using flowarrest::testing::count_lines;

} // namespace

TEST_F(PostprocessCli, HelpAndVersion) {
    EXPECT_EQ(run("--help").code, 0);
    EXPECT_NE(run("--help").out.find("lognormal"), std::string::npos);
    const CommandResult v = run("--version");
    EXPECT_EQ(v.code, 0);
    EXPECT_EQ(v.out.rfind("postprocess (flowarrest) ", 0), 0u);
    EXPECT_EQ(run("bootstrap --help").code, 0);
}

TEST_F(PostprocessCli, UsageErrorsExitTwoWithOneLine) {
    for (const char* args : {"", "frob", "lognormal --no-such-option", "survival --band cubic",
                             "bootstrap --resamples 1", "lognormal --confidence 2",
                             "ensemble --mean-interval bayes", "ensemble --mean-min-arrested 0"}) {
        const CommandResult r = run(args, "1\n2\n");
        EXPECT_EQ(r.code, 2) << args;
        EXPECT_EQ(count_lines(r.err), 1) << args << ": " << r.err;
        EXPECT_EQ(r.err.rfind("postprocess: error: ", 0), 0u) << r.err;
        EXPECT_TRUE(r.out.empty()) << args;
    }
}

TEST_F(PostprocessCli, BadDataNamesFileAndLineAndWritesNothing) {
    const fs::path out = dir_ / "result.tsv";
    struct Case {
        const char* text;
        const char* expect;
    } cases[] = {{"1\n2\nabc\n", ":3: column 't': 'abc' is not a number"},
                 {"1\nnan\n", ":2: column 't': nan is not finite"},
                 {"1\ninf\n", ":2: column 't': inf is not finite"},
                 {"1\n0\n", ":2: column 't': arrest times must be > 0"},
                 {"1\n-5\n", ":2: column 't': arrest times must be > 0"},
                 {"", "no data rows"},
                 {"t\tarrested\n1\t1\n2\t3\n", ":3: column 'arrested' must be 0 or 1"}};
    for (const auto& c : cases) {
        const fs::path in = file("data.tsv", c.text);
        const CommandResult r = run("lognormal --out " + out.string() + " " + in.string());
        EXPECT_EQ(r.code, 2) << c.text; // bad input
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(in.string()), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
        EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
    }
}

TEST_F(PostprocessCli, DegenerateFitIsAnErrorNotANaN) {
    const CommandResult r = run("lognormal", "3\n3\n3\n");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("degenerate"), std::string::npos);
    EXPECT_TRUE(r.out.empty());
}

TEST_F(PostprocessCli, OutputReadsBackExactlyAndRecordsTheVersion) {
    const CommandResult r = run("lognormal", "# name\n1.5\n2.25\n100\n");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("# postprocess ", 0), 0u);
    EXPECT_EQ(r.out.find("nan"), std::string::npos);
    // m = mean of logs, printed shortest-exact: parse and compare bit for bit.
    std::istringstream lines(r.out);
    std::string comment, header, row;
    std::getline(lines, comment);
    std::getline(lines, header);
    std::getline(lines, row);
    std::istringstream fields(row);
    std::string n, na, m;
    std::getline(fields, n, '\t');
    std::getline(fields, na, '\t');
    std::getline(fields, m, '\t');
    const double expected = (std::log(1.5) + std::log(2.25) + std::log(100.0)) / 3.0;
    EXPECT_EQ(std::stod(m), expected);
}

TEST_F(PostprocessCli, EnsembleMuIsTheArrestedStatesMean) {
    // Two arrested runs (mu 0.30, 0.32) and one flowing run (mu 0.60): the group's mu is
    // 0.31, mu_all 0.40666...; a group without arrests has mu NA. Exact to print precision.
    const fs::path in = file(
        "runs.tsv", kRecordHeader + "1\t1e-5\t1e-4\t10\t1\t1\t100\t1000\t0.30\t0.59\t4\t1\t1\n"
                                    "1\t1e-5\t1e-4\t10\t2\t1\t300\t1000\t0.32\t0.59\t4\t1\t1\n"
                                    "1\t1e-5\t1e-4\t10\t3\t0\t700\t1000\t0.60\t0.50\t1\t1\t1\n"
                                    "1\t2e-5\t1e-4\t10\t1\t0\t1000\t1000\t0.70\t0.50\t1\t1\t1\n");
    const CommandResult e = run("ensemble --resamples 200 " + in.string());
    ASSERT_EQ(e.code, 0) << e.err;
    std::istringstream lines(e.out);
    std::string line, names;
    std::getline(lines, line); // comment
    std::getline(lines, names);
    std::vector<std::vector<std::string>> rows;
    while (std::getline(lines, line))
        rows.push_back(tab_fields(line));
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(names.substr(0, names.find('\t', names.find('\t') + 1) + 3), "mu_s\ttau_a\tmu");
    EXPECT_NEAR(std::stod(rows[0][2]), 0.31, 1e-12);
    EXPECT_NEAR(std::stod(rows[0][16]), (0.30 + 0.32 + 0.60) / 3.0, 1e-12);
    EXPECT_EQ(rows[1][2], "NA");
    EXPECT_NEAR(std::stod(rows[1][16]), 0.70, 1e-12);
}

TEST_F(PostprocessCli, EnsembleMeanIntervalIsTheProfileAndOpenWhenCensoringAllowsAnyMean) {
    // One arrest at 50 and seven runs flowing at 100 (Lognormal.MeanProfileIntervalIsOpen...):
    // by default the profile interval, open above, so ln_mean_lo and _hi are NA and powerlaw
    // leaves the point out; --mean-interval wald gives the delta-method limits, and the
    // comment line says which was used.
    std::string text = kRecordHeader + "1\t1e-5\t1e-4\t10\t1\t1\t50\t100\t0.30\t0.59\t4\t1\t1\n";
    for (int seed = 2; seed <= 8; ++seed)
        text += "1\t1e-5\t1e-4\t10\t" + std::to_string(seed) +
                "\t0\t100\t100\t0.30\t0.59\t4\t1\t1\n";
    const fs::path in = file("runs.tsv", text);
    const auto row_of = [](const std::string& out) {
        std::istringstream lines(out);
        std::string comment, names, row;
        std::getline(lines, comment);
        std::getline(lines, names);
        std::getline(lines, row);
        std::map<std::string, std::string> m;
        const auto n = tab_fields(names), v = tab_fields(row);
        for (std::size_t k = 0; k < n.size() && k < v.size(); ++k)
            m[n[k]] = v[k];
        m["#"] = comment;
        return m;
    };
    const CommandResult p = run("ensemble --resamples 200 " + in.string());
    ASSERT_EQ(p.code, 0) << p.err;
    auto r = row_of(p.out);
    EXPECT_NE(r["#"].find("mean_interval=profile"), std::string::npos) << r["#"];
    EXPECT_NE(r["ln_mean"], "NA");
    EXPECT_EQ(r["ln_mean_lo"], "NA");
    EXPECT_EQ(r["ln_mean_hi"], "NA");
    const CommandResult w = run("ensemble --resamples 200 --mean-interval wald " + in.string());
    ASSERT_EQ(w.code, 0) << w.err;
    r = row_of(w.out);
    EXPECT_NE(r["#"].find("mean_interval=wald"), std::string::npos) << r["#"];
    EXPECT_LT(std::stod(r["ln_mean_lo"]), std::stod(r["ln_mean"]));
    EXPECT_GT(std::stod(r["ln_mean_hi"]), std::stod(r["ln_mean"]));
}

TEST_F(PostprocessCli, ARunawayRunIsCensoredAtTheTimeItReached) {
    // Arrests at 100 and 200, and a run censored early at t_c = 50 < t_max = 1000 (a runaway
    // flow). Kaplan-Meier: at t = 100 two runs are at risk, so C drops to 1/2 (it would be
    // 2/3 were the run censored at t_max).
    const fs::path in = file(
        "runs.tsv", kRecordHeader + "1\t1e-5\t1e-4\t10\t1\t1\t100\t1000\t0.3\t0.59\t4\t1\t1\n"
                                    "1\t1e-5\t1e-4\t10\t2\t0\t50\t1000\t0.6\t0.50\t1\t1\t1\n"
                                    "1\t1e-5\t1e-4\t10\t3\t1\t200\t1000\t0.3\t0.59\t4\t1\t1\n");
    const CommandResult r = run("survival " + in.string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::istringstream lines(r.out);
    std::string line;
    bool seen = false;
    while (std::getline(lines, line)) {
        if (line.rfind("100\t", 0) != 0)
            continue;
        const auto v = tab_fields(line);
        ASSERT_GE(v.size(), 4u) << line;
        EXPECT_EQ(v[1], "2") << line; // at risk
        EXPECT_NEAR(std::stod(v[3]), 0.5, 1e-12) << line;
        seen = true;
    }
    EXPECT_TRUE(seen) << r.out;
}

// Issue 15: a point past the divergence is left out of the fit, named on stderr and in the
// 'excluded' column; --keep-all fits it; a fraction outside [0, 1] is a usage error.
TEST_F(PostprocessCli, PowerlawLeavesOutPointsPastTheDivergence) {
    std::ostringstream t;
    t << "mu_s\tmu\ttbar\tn\tn_arrested\n";
    for (int k = 0; k < 8; ++k) {
        const double mu = 0.1 + 0.03 * k; // up to 0.31
        t << "1\t" << mu << "\t" << 100.0 + 20.0 / (0.35 - mu) << "\t20\t20\n";
    }
    t << "1\t0.37\t150\t20\t4\n"; // few arrests, and tbar falls
    const fs::path in = file("points.tsv", t.str());
    const CommandResult p = run("powerlaw --unweighted " + in.string());
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_NE(p.err.find("left out mu = 0.37"), std::string::npos) << p.err;
    EXPECT_NE(p.out.find("\tok\t"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("\t0.37\t1\t"), std::string::npos) << p.out; // excluded, fit_ok
    const CommandResult all = run("powerlaw --unweighted --keep-all " + in.string());
    ASSERT_EQ(all.code, 0) << all.err;
    EXPECT_EQ(all.err.find("left out"), std::string::npos) << all.err;
    EXPECT_NE(all.out.find("\tdegenerate\t"), std::string::npos) << all.out; // kept: wrecked
    EXPECT_NE(all.out.find("\tnone\t0\tNA\tNA\tNA\tNA\n"), std::string::npos) << all.out;
    const CommandResult bad = run("powerlaw --min-arrested-fraction 2 " + in.string());
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--min-arrested-fraction"), std::string::npos) << bad.err;
}

// --pdg-scale: where the points scatter more than their intervals say (chi^2/dof > 1), the
// standard errors grow by sqrt(chi^2/dof) and both profile intervals widen; where they do not
// (chi^2/dof < 1) nothing changes.
TEST_F(PostprocessCli, PowerlawPdgScaleWidensOnlyWhatTheScatterDisowns) {
    auto points = [&](const std::string& name, double scatter) {
        std::ostringstream t;
        t << "mu_s\tmu\ttbar\ttbar_lo\ttbar_hi\n";
        for (int k = 0; k < 9; ++k) {
            const double mu = 0.15 + 0.025 * k; // up to 0.35
            const double tbar =
                (2000.0 + 300.0 / (0.40 - mu)) * std::exp(k % 2 == 0 ? scatter : -scatter);
            t << "1\t" << mu << "\t" << tbar << "\t" << tbar * std::exp(-1.96 * 0.05) << "\t"
              << tbar * std::exp(1.96 * 0.05) << "\n";
        }
        return file(name, t.str());
    };
    auto text = [](const std::string& out, const std::string& name) {
        std::istringstream lines(out);
        std::string line, header;
        while (std::getline(lines, line))
            if (!line.empty() && line[0] != '#') {
                if (header.empty()) {
                    header = line;
                    continue;
                }
                break;
            }
        auto split = [](const std::string& s) {
            std::vector<std::string> f;
            std::istringstream in(s);
            for (std::string x; std::getline(in, x, '\t');)
                f.push_back(x);
            return f;
        };
        const auto h = split(header), v = split(line);
        for (std::size_t i = 0; i < h.size() && i < v.size(); ++i)
            if (h[i] == name)
                return v[i];
        ADD_FAILURE() << name << " not in " << out;
        return std::string("0");
    };
    auto column = [&](const std::string& out, const std::string& name) {
        return std::stod(text(out, name));
    };
    // 15% alternating scatter on 5% errors: chi^2/dof ~ 9.
    const fs::path noisy = points("noisy.tsv", 0.15);
    const CommandResult plain = run("powerlaw " + noisy.string());
    const CommandResult scaled = run("powerlaw --pdg-scale " + noisy.string());
    ASSERT_EQ(plain.code, 0) << plain.err;
    ASSERT_EQ(scaled.code, 0) << scaled.err;
    EXPECT_NE(scaled.out.find("pdg_scale=1"), std::string::npos);
    const double s = column(plain.out, "reduced_chi2");
    ASSERT_GT(s, 2.0);
    EXPECT_EQ(column(plain.out, "mu_c"), column(scaled.out, "mu_c")); // the fit is the same
    EXPECT_NEAR(column(scaled.out, "se_mu_c") / column(plain.out, "se_mu_c"), std::sqrt(s),
                1e-9 * std::sqrt(s));
    EXPECT_NEAR(column(scaled.out, "se_alpha") / column(plain.out, "se_alpha"), std::sqrt(s),
                1e-9 * std::sqrt(s));
    EXPECT_LT(column(scaled.out, "mu_c_lo"), column(plain.out, "mu_c_lo"));
    EXPECT_LT(column(scaled.out, "alpha_lo"), column(plain.out, "alpha_lo"));
    // No scatter beyond the intervals (chi^2 = 0 up to the fit's tolerance): the same table
    // (alpha_hi is NA in both: 5% errors on these points leave alpha open above).
    const fs::path clean = points("clean.tsv", 0.0);
    const CommandResult a = run("powerlaw " + clean.string());
    const CommandResult b = run("powerlaw --pdg-scale " + clean.string());
    ASSERT_EQ(a.code, 0) << a.err;
    ASSERT_EQ(b.code, 0) << b.err;
    ASSERT_LT(column(a.out, "reduced_chi2"), 1.0);
    for (const char* c : {"se_mu_c", "se_alpha", "mu_c_lo", "mu_c_hi", "alpha_lo", "alpha_hi"})
        EXPECT_EQ(text(a.out, c), text(b.out, c)) << c;
}

// Exact power laws t0 + 20 / (mu_c - mu) at two frictions, 7 points each: mu_s = 0.001 with
// mu_c 0.13 and t0 100, mu_s = 1 with mu_c 0.36 and t0 300.
std::string two_exact_laws_with_t0() {
    std::ostringstream t;
    t.precision(17);
    t << "mu_s\tmu\ttbar\n";
    for (const auto& [mu_s, mu_c, t0] : {std::tuple{0.001, 0.13, 100.0}, std::tuple{1.0, 0.36, 300.0}})
        for (int k = 0; k < 7; ++k) {
            const double mu = mu_c * (0.4 + 0.09 * k);
            t << mu_s << "\t" << mu << "\t" << t0 + 20.0 * std::pow(mu_c - mu, -1.0) << "\n";
        }
    return t.str();
}

// --fix-mu-c: mu_c held per group (GROUP=VALUE,...) or for all; the points at or above it
// are left out and named; the fit gives alpha and no mu_c error or profile; a group without
// a value, a group not in the table and text that is not a number are usage errors.
// --fix-t0 per group (GROUP=VALUE,...), as --fix-mu-c: exact points with t0 = 100 and 300 at the
// two frictions, each held at its truth, give mu_c and alpha to the optimiser's tolerance and no
// t0 error; a group without a value, or a value for a group not in the table, is refused.
TEST_F(PostprocessCli, PowerlawHoldsT0PerGroup) {
    const fs::path in = file("held_t0.tsv", two_exact_laws_with_t0());
    const CommandResult p = run("powerlaw --unweighted --fix-t0 0.001=100,1=300 " + in.string());
    ASSERT_EQ(p.code, 0) << p.err;
    std::istringstream lines(p.out);
    std::string line;
    int rows = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("mu_s", 0) == 0)
            continue;
        const auto v = tab_fields(line);
        ASSERT_GE(v.size(), 23u) << line;
        const double mu_c = v[0] == "1" ? 0.36 : 0.13;
        EXPECT_NEAR(std::stod(v[2]), mu_c, 1e-6 * mu_c) << line;
        EXPECT_NEAR(std::stod(v[4]), 1.0, 1e-5) << line;
        EXPECT_EQ(v[6], v[0] == "1" ? "300" : "100") << line; // t0 as held
        EXPECT_EQ(v[7], "NA") << line;                          // no error of a held value
        EXPECT_EQ(v[15], "ok") << line;
        ++rows;
    }
    EXPECT_EQ(rows, 2) << p.out;
    const CommandResult missing = run("powerlaw --unweighted --fix-t0 1=300 " + in.string());
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("--fix-t0 gives no value for mu_s = 0.001"), std::string::npos)
        << missing.err;
    const CommandResult absent = run("powerlaw --unweighted --fix-t0 0.001=1,1=3,0.5=2 " + in.string());
    EXPECT_EQ(absent.code, 2);
    EXPECT_NE(absent.err.find("--fix-t0 names mu_s = 0.5"), std::string::npos) << absent.err;
    const CommandResult one = run("powerlaw --unweighted --fix-t0 50 " + in.string());
    EXPECT_EQ(one.code, 0) << one.err; // one value for both groups
    EXPECT_NE(one.out.find("t0 fixed"), std::string::npos) << one.out;
}

TEST_F(PostprocessCli, PowerlawFitsT0WithinARangePerGroup) {
    // Exact laws with t0 = 100 and 300: a range holding the truth recovers it; a range below
    // it puts t0 on its upper end (the fit's message says which range); bad ranges refused.
    const fs::path in = file("range_t0.tsv", two_exact_laws_with_t0());
    const CommandResult p = run("powerlaw --unweighted --t0-range 0.001=50:150,1=100:200 " + in.string());
    ASSERT_EQ(p.code, 0) << p.err;
    std::istringstream lines(p.out);
    std::string line;
    int rows = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("mu_s", 0) == 0)
            continue;
        const auto v = tab_fields(line);
        ASSERT_GE(v.size(), 23u) << line;
        if (v[0] == "1") { // the truth 300 lies above the range: t0 at its end, 200
            EXPECT_NEAR(std::stod(v[6]), 200.0, 1e-6) << line;
            EXPECT_NE(v[16].find("t0 in [100, 200]"), std::string::npos) << line;
        } else {
            EXPECT_NEAR(std::stod(v[6]), 100.0, 1e-3) << line;
            EXPECT_NEAR(std::stod(v[2]), 0.13, 1e-6) << line;
        }
        ++rows;
    }
    EXPECT_EQ(rows, 2) << p.out;
    for (const std::string bad : {"200:100", "1=50", "x:100", "0.001=1:2,0.001=1:3"}) {
        const CommandResult r = run("powerlaw --unweighted --t0-range " + bad + " " + in.string());
        EXPECT_EQ(r.code, 2) << bad;
        EXPECT_NE(r.err.find("--t0-range"), std::string::npos) << r.err;
        EXPECT_EQ(r.out, "") << bad;
    }
    const CommandResult both = run("powerlaw --unweighted --t0-range 1:2 --fix-t0 5 " + in.string());
    EXPECT_EQ(both.code, 2);
    EXPECT_NE(both.err.find("either held or fitted in a range"), std::string::npos) << both.err;
    const CommandResult missing = run("powerlaw --unweighted --t0-range 1=100:200 " + in.string());
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("--t0-range gives no value for mu_s = 0.001"), std::string::npos)
        << missing.err;
}

TEST_F(PostprocessCli, CampaignTakesOneT0OrOneRange) {
    // A campaign is one friction: one held t0 or one LO:HI range, recorded in the comment;
    // per-group forms, bad numbers and both at once are usage errors with one line.
    const fs::path in = file("no_runs.tsv", "mu_s\ttau_a\tp_a\tN\tseed\tarrested\tt_c\tt_max\tmu\tphi\tZ\tsteps\twall_s\n");
    const CommandResult ok = run("campaign --mu-s 1 --t0-range 562.4:794.3 " + in.string());
    ASSERT_EQ(ok.code, 0) << ok.err;
    EXPECT_NE(ok.out.find("t0_range=562.4:794.3"), std::string::npos) << ok.out;
    EXPECT_NE(ok.out.find("ratio"), std::string::npos) << ok.out; // the first bracket's runs
    const CommandResult held = run("campaign --mu-s 1 --fix-t0 794.3 " + in.string());
    ASSERT_EQ(held.code, 0) << held.err;
    EXPECT_NE(held.out.find("fix_t0=794.3"), std::string::npos) << held.out;
    for (const std::string bad : {"--t0-range 1=500:800", "--t0-range 800:500", "--fix-t0 1=3",
                                   "--fix-t0 x", "--fix-t0 500 --t0-range 100:200"}) {
        const CommandResult r = run("campaign --mu-s 1 " + bad + " " + in.string());
        EXPECT_EQ(r.code, 2) << bad;
        EXPECT_EQ(r.out, "") << bad;
        EXPECT_NE(r.err.find("t0"), std::string::npos) << bad << ": " << r.err;
    }
}

TEST_F(PostprocessCli, PowerlawHoldsMuCPerGroup) {
    std::ostringstream t;
    t.precision(17);
    t << "mu_s\tmu\ttbar\n";
    for (const auto& [mu_s, mu_c, alpha] : {std::tuple{0.001, 0.13, 0.5}, std::tuple{1.0, 0.36, 2.0}})
        for (int k = 0; k < 7; ++k) {
            const double mu = mu_c * (0.4 + 0.09 * k); // 0.4 to 0.94 of mu_c
            t << mu_s << "\t" << mu << "\t" << 100.0 + 20.0 * std::pow(mu_c - mu, -alpha) << "\n";
        }
    t << "1\t0.37\t1e7\n"; // above the held 0.36 (and tbar still rising: the screen keeps it)
    const fs::path in = file("held.tsv", t.str());
    const CommandResult p = run("powerlaw --unweighted --fix-mu-c 0.001=0.13,1=0.36 " + in.string());
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_NE(p.err.find("left out mu = 0.37: at or above the fixed mu_c 0.36"), std::string::npos)
        << p.err;
    std::istringstream lines(p.out);
    std::string line;
    int rows = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("mu_s", 0) == 0)
            continue;
        const auto v = tab_fields(line);
        ASSERT_GE(v.size(), 21u) << line;
        const double alpha_true = v[0] == "1" ? 2.0 : 0.5;
        EXPECT_EQ(v[2], v[0] == "1" ? "0.36" : "0.13") << line; // mu_c as held
        EXPECT_EQ(v[3], "NA") << line;                             // no error of a held value
        // Exact points: alpha to the optimiser's tolerance (1e-6 relative).
        EXPECT_NEAR(std::stod(v[4]), alpha_true, 1e-6 * alpha_true) << line;
        EXPECT_EQ(v[15], "ok") << line;
        EXPECT_EQ(v[19], "NA") << line; // no profile of a held mu_c
        ++rows;
    }
    EXPECT_EQ(rows, 2) << p.out;
    const CommandResult one = run("powerlaw --unweighted --fix-mu-c 0.5 " + in.string());
    EXPECT_EQ(one.code, 0) << one.err; // one value for both groups
    const CommandResult missing = run("powerlaw --unweighted --fix-mu-c 1=0.36 " + in.string());
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("no value for mu_s = 0.001"), std::string::npos) << missing.err;
    const CommandResult absent =
        run("powerlaw --unweighted --fix-mu-c 0.001=0.13,1=0.36,0.5=0.3 " + in.string());
    EXPECT_EQ(absent.code, 2);
    EXPECT_NE(absent.err.find("mu_s = 0.5, which is not in the table"), std::string::npos)
        << absent.err;
    const CommandResult text = run("powerlaw --fix-mu-c 1=high " + in.string());
    EXPECT_EQ(text.code, 2);
    EXPECT_NE(text.err.find("--fix-mu-c: 'high' is not a number"), std::string::npos) << text.err;
}

TEST_F(PostprocessCli, EnsemblePipesIntoPowerlaw) {
    // Synthetic simulate records: two frictions, six stresses each, 60 runs per stress with
    // log-normal t_c whose mean diverges at mu_c = 0.12 (mu_s 0.001) and 0.35 (mu_s 1).
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::ostringstream runs;
    runs << kRecordHeader;
    int seed = 0;
    for (const auto& [mu_s, mu_c] : {std::pair{0.001, 0.12}, std::pair{1.0, 0.35}}) {
        for (int k = 0; k < 6; ++k) {
            const double mu = mu_c * (0.6 + 0.065 * k);
            const double mean = 200.0 + 5.0 / (mu_c - mu);
            const double s = 0.8;
            const double m = std::log(mean) - 0.5 * s * s;
            for (int r = 0; r < 60; ++r) {
                const double t = std::exp(m + s * normal(rng));
                const double t_max = 1e6;
                const int arrested = t < t_max;
                runs << mu_s << "\t" << 1e-4 * mu << "\t1e-4\t1000\t" << ++seed << "\t" << arrested
                     << "\t" << (arrested ? t : t_max) << "\t" << t_max << "\t" << mu
                     << "\t0.6\t4\t1\t1\n";
            }
        }
    }
    const fs::path in = file("runs.tsv", runs.str());
    const fs::path ensemble = dir_ / "ensemble.tsv";
    const CommandResult e =
        run("ensemble --resamples 2000 --out " + ensemble.string() + " " + in.string());
    ASSERT_EQ(e.code, 0) << e.err;
    const std::string text = slurp(ensemble);
    EXPECT_EQ(count_lines(text), 2 + 12); // comment, header, one row per group
    const CommandResult p = run("powerlaw " + ensemble.string());
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_EQ(count_lines(p.out), 2 + 2); // one row per friction
    EXPECT_NE(p.out.find("\tok\t"), std::string::npos) << p.out;
    // tabulate: one row per friction from both tables, in any order.
    std::ofstream(dir_ / "powerlaw.tsv") << p.out;
    const std::string tab = std::string(TABULATE_BIN) + " " + (dir_ / "powerlaw.tsv").string() +
                            " " + ensemble.string() + " > " + (dir_ / "table.tsv").string();
    ASSERT_EQ(WEXITSTATUS(std::system(tab.c_str())), 0);
    const std::string table = slurp(dir_ / "table.tsv");
    EXPECT_EQ(count_lines(table), 2 + 2) << table;
    EXPECT_NE(
        table.find(
            "mu_s\tmu_c\tmu_c_err\tphi_c\tphi_c_err\talpha\talpha_err\tt0\tn_runs\tn_arrested\t"
            "mu_c_bracket_lo\tmu_c_bracket_hi\tmu_c_lo\tmu_c_hi\talpha_lo\talpha_hi\n"),
        std::string::npos);
    // The profile interval of mu_c holds the estimate, and at mu_s = 1 the truth 0.35.
    {
        std::istringstream rows(table);
        std::string line;
        int checked = 0;
        while (std::getline(rows, line)) {
            if (line.empty() || line[0] == '#' || line.rfind("mu_s", 0) == 0)
                continue;
            std::vector<std::string> f;
            std::istringstream fields(line);
            for (std::string x; std::getline(fields, x, '\t');)
                f.push_back(x);
            ASSERT_EQ(f.size(), 16u) << line;
            EXPECT_EQ(f[11], "NA") << line; // no upper end of the bracket: every run arrested
            // alpha's profile interval holds alpha (its upper end may be open: NA).
            EXPECT_LE(std::stod(f[14]), std::stod(f[5])) << line;
            if (f[15] != "NA") {
                EXPECT_GE(std::stod(f[15]), std::stod(f[5])) << line;
            }
            if (f[12] == "NA" || f[13] == "NA")
                continue;
            EXPECT_LE(std::stod(f[12]), std::stod(f[1])) << line;
            EXPECT_GE(std::stod(f[13]), std::stod(f[1])) << line;
            if (f[0] == "1") {
                EXPECT_LE(std::stod(f[12]), 0.35) << line;
                EXPECT_GE(std::stod(f[13]), 0.35) << line;
            }
            ++checked;
        }
        EXPECT_GE(checked, 1) << table;
    }
    // phi_c: every synthetic run has phi = 0.6 (the mean is 0.6 to round-off, its error ~1e-16).
    EXPECT_NE(table.find("\t0.6000000000000"), std::string::npos) << table;
    // 6 x 60 runs, all arrested; so the model-free bracket of mu_c has its lower end at the
    // largest ratio (mu = 0.35 x 0.925 = 0.32375 at mu_s = 1) and no upper end (NA, below).
    EXPECT_NE(table.find("\t360\t360\t0.32375"), std::string::npos) << table;
    const std::string md = std::string(TABULATE_BIN) + " --format markdown " + ensemble.string() +
                           " " + (dir_ / "powerlaw.tsv").string() + " > " +
                           (dir_ / "table.md").string();
    ASSERT_EQ(WEXITSTATUS(std::system(md.c_str())), 0);
    EXPECT_EQ(slurp(dir_ / "table.md").rfind("| mu_s | mu_c |", 0), 0u);
    const std::string tex = std::string(TABULATE_BIN) + " --format latex " + ensemble.string() +
                            " " + (dir_ / "powerlaw.tsv").string() + " > " +
                            (dir_ / "table.tex").string();
    ASSERT_EQ(WEXITSTATUS(std::system(tex.c_str())), 0);
    EXPECT_NE(slurp(dir_ / "table.tex").find("\\begin{tabular}"), std::string::npos);
    const std::string bad =
        std::string(TABULATE_BIN) + " " + in.string() + " 2> " + (dir_ / "tab.err").string();
    EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2); // bad input: records are neither table
    EXPECT_NE(slurp(dir_ / "tab.err").find("neither an ensemble table"), std::string::npos);
    // The same through a pipe.
    const std::string cmd = std::string(POSTPROCESS_BIN) + " ensemble --resamples 2000 " +
                            in.string() + " | " + POSTPROCESS_BIN + " powerlaw > " +
                            (dir_ / "pipe.txt").string();
    ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
    EXPECT_EQ(slurp(dir_ / "pipe.txt"), p.out);
}

namespace {
TEST_F(PostprocessCli, KsComparesTheArrestTimesOfTwoFiles) {
    // scipy: ks_2samp([1,2,2,3,4,5], [2,3,3,6,7], method="exact") = (0.4, 0.6883116883116883);
    // the censored rows (arrested = 0) are left out and counted.
    const fs::path a = file("a.tsv", "t_c\tarrested\n1\t1\n2\t1\n2\t1\n3\t1\n4\t1\n5\t1\n9\t0\n");
    const fs::path b = file("b.tsv", "t_c\tarrested\n2\t1\n3\t1\n3\t1\n6\t1\n7\t1\n");
    const CommandResult r = run("ks " + a.string() + " " + b.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("n_a\tn_b\tcensored_a\tcensored_b\tstatistic\tp_value\n6\t5\t1\t0\t0.4\t"
                         "0.68831168831168"),
              std::string::npos)
        << r.out;
    const CommandResult one = run("ks " + a.string());
    EXPECT_EQ(one.code, 2);
    EXPECT_EQ(count_lines(one.err), 1) << one.err;
    const fs::path none = file("none.tsv", "t_c\tarrested\n5\t0\n");
    const CommandResult empty = run("ks " + a.string() + " " + none.string() + " --out " +
                                    (dir_ / "ks.tsv").string());
    EXPECT_NE(empty.code, 0);
    EXPECT_EQ(count_lines(empty.err), 1) << empty.err;
    EXPECT_FALSE(fs::exists(dir_ / "ks.tsv"));
}
} // namespace

namespace {
TEST_F(PostprocessCli, TabulateBracketsMuCFromTheOutcomesAlone) {
    // Largest ratio with at least half arrested: 3e-5 (5 of 10), its arrested runs' mu 0.31;
    // the next larger ratio has 2 of 10: all its runs' mu, 0.41. No powerlaw table: no fit.
    const fs::path ensemble = file("ensemble.tsv", "mu_s\ttau_a\tmu\tn\tn_arrested\tphi\tphi_sd\tmu_all\n"
                                                   "1\t1e-5\t0.11\t10\t10\t0.59\t0.001\t0.11\n"
                                                   "1\t3e-5\t0.31\t10\t5\t0.59\t0.001\t0.305\n"
                                                   "1\t2e-5\t0.21\t10\t6\t0.59\t0.001\t0.21\n"
                                                   "1\t5e-5\tNA\t10\t0\tNA\tNA\t0.52\n"
                                                   "1\t4e-5\t0.40\t10\t2\t0.59\t0.001\t0.41\n");
    const std::string cmd = std::string(TABULATE_BIN) + " " + ensemble.string() + " > " +
                            (dir_ / "table.tsv").string();
    ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
    const std::string table = slurp(dir_ / "table.tsv");
    EXPECT_NE(table.find("\t50\t23\t0.31\t0.41\tNA\tNA\tNA\tNA\n"), std::string::npos) << table;
}
} // namespace

TEST_F(PostprocessCli, BoundaryReadsRecordsAtAHorizonAndAnyZeroOneOutcome) {
    // mu_s = 1: ratios 0.1-0.5, arrested by T = 500 below and not above, with two runs on the
    // wrong side; mu_s = 0.5: one run censored at 200, before T, so its outcome is unknown.
    std::string records = kRecordHeader, plain = "ratio\tlog_slope\ty\n";
    const double ratios[] = {0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.4, 0.4, 0.5, 0.5};
    const int arrested_by_t[] = {1, 1, 1, 0, 1, 1, 0, 1, 0, 0};
    for (int k = 0; k < 10; ++k) {
        const bool a = arrested_by_t[k];
        // An arrest after T counts as not arrested by T.
        records += "1\t" + std::to_string(ratios[k] * 1e-4) + "\t1e-4\t10\t" + std::to_string(k) +
                   (a ? "\t1\t300\t1000" : (k % 2 ? "\t1\t800\t1000" : "\t0\t1000\t1000")) +
                   "\t0.3\t0.59\t4\t1\t1\n";
        plain += std::to_string(ratios[k]) + (a ? "\t-3.5\t1\n" : "\t-0.2\t0\n");
    }
    records += "0.5\t1e-5\t1e-4\t10\t1\t0\t200\t200\t0.3\t0.59\t4\t1\t1\n";
    const fs::path in = file("runs.tsv", records), flow = file("flow.tsv", plain);
    const CommandResult r = run("boundary --by-time 500 " + in.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("mu_s=0.5 N=10: 1 runs censored before --by-time 500"), std::string::npos)
        << r.err;
    std::istringstream lines(r.out);
    std::string line;
    std::getline(lines, line); // comment
    std::getline(lines, line);
    EXPECT_EQ(line, "mu_s\tN\tn\tn_low_side\tx50\tx50_lo\tx50_hi\twidth\twidth_lo\twidth_hi\tstatus");
    std::vector<std::vector<std::string>> rows;
    while (std::getline(lines, line))
        rows.push_back(tab_fields(line));
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0][0], "0.5");
    EXPECT_EQ(rows[0][2], "1"); // the run counts, though its outcome at T is unknown
    EXPECT_EQ(rows[0][10], "invalid_input");
    EXPECT_EQ(rows[1][2], "10");
    EXPECT_EQ(rows[1][3], "6");
    EXPECT_EQ(rows[1][10], "ok");
    const double x50 = std::stod(rows[1][4]);
    EXPECT_GT(x50, 0.2);
    EXPECT_LT(x50, 0.45);
    // The same outcomes as a plain 0/1 column, and as log_slope <= -1: the same fit, to 1e-9
    // relative (the records' ratio is tau_a / p_a, which rounds differently from the plain one).
    for (const std::string args : {"--outcome-column y", "--outcome-column log_slope --outcome-at-most -1"}) {
        const CommandResult p = run("boundary " + args + " " + flow.string());
        ASSERT_EQ(p.code, 0) << p.err;
        std::istringstream pl(p.out);
        std::getline(pl, line);
        std::getline(pl, line);
        std::getline(pl, line);
        const auto f = tab_fields(line);
        ASSERT_EQ(f.size(), 9u) << line; // no group columns in this table
        EXPECT_NEAR(std::stod(f[2]), x50, 1e-9 * x50) << args;
    }
    // A value other than 0/1 without --outcome-at-most: one line naming the file and line.
    const CommandResult bad = run("boundary --outcome-column log_slope " + flow.string());
    EXPECT_EQ(bad.code, 2);
    EXPECT_EQ(count_lines(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("flow.tsv:2: 'log_slope' must be 0 or 1"), std::string::npos) << bad.err;
    EXPECT_TRUE(bad.out.empty());
    // A step has no estimate: its row says so (NA, degenerate), with the step on stderr.
    const fs::path step = file("step.tsv", "ratio\ty\n0.1\t1\n0.2\t1\n0.3\t0\n0.4\t0\n");
    const CommandResult s = run("boundary --outcome-column y " + step.string());
    EXPECT_EQ(s.code, 0);
    EXPECT_NE(s.err.find("a step"), std::string::npos) << s.err;
    EXPECT_NE(s.out.find("4\t2\tNA\tNA\tNA\tNA\tNA\tNA\tdegenerate"), std::string::npos) << s.out;
}

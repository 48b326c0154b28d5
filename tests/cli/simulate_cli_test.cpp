// simulate as a user runs it: exit codes, one-line errors, no output file on failure,
// bit-identical runs per seed, the HDF5 run file and its record.
#include "support/cli.hpp"
#include "support/tsv.hpp"

#include "sim/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using flowarrest::testing::tab_fields;

namespace fs = std::filesystem;

using flowarrest::testing::slurp;

using Result = flowarrest::testing::CommandResult;

class SimulateCli : public flowarrest::testing::ScratchDirTest {
  protected:
    Result run(const std::string& args) {
        return flowarrest::testing::run_shell(std::string(SIMULATE_BIN) + " " + args, dir_);
    }
};

int lines(const std::string& s) { return flowarrest::testing::count_lines(s); }

// A run of a few hundred steps: 100 spheres to t = 20.
const std::string kQuick = "--n 100 --t-max 20 --mu-s 0.5 ";
// The cell of the runs before the control modes (PK2 against the dilute cube, one mass, no
// quench): its flows run away, which the runaway tests need.
const std::string kLegacyPk2 = "--control pk2 --cell-mass-factor 1 --volume-mass-factor 1 "
                               "--volume-quench off --volume-damping 0 "
                               "--arrest-rate deviatoric --arrest-criterion first_crossing ";

// (Not std::regex: GCC 12's <regex> warns under the sanitizers' -Werror build.)
bool is_version_with_commit(const std::string& text) {
    std::size_t k = 0;
    const auto digits = [&] {
        const std::size_t start = k;
        while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])))
            ++k;
        return k > start;
    };
    const auto literal = [&](const std::string& word) {
        if (text.compare(k, word.size(), word) != 0)
            return false;
        k += word.size();
        return true;
    };
    if (!(digits() && literal(".") && digits() && literal(".") && digits() && literal("+")))
        return false;
    if (!literal("unknown")) {
        if (!literal("g"))
            return false;
        const std::size_t start = k;
        while (k < text.size() && std::isxdigit(static_cast<unsigned char>(text[k])) &&
               !std::isupper(static_cast<unsigned char>(text[k])))
            ++k;
        if (k - start < 12)
            return false;
        literal(".dirty");
    }
    return text.substr(k) == "\n";
}

} // namespace

TEST_F(SimulateCli, HelpListsEveryOptionWithItsDefault) {
    const Result r = run("--help");
    EXPECT_EQ(r.code, 0);
    for (const char* o : {"--scene", "--n", "--mu-s", "--tau", "--p", "--phi0", "--dt", "--seed",
                          "--t-max", "--out", "--header", "--progress", "--cell-damping"})
        EXPECT_NE(r.out.find(o), std::string::npos) << o;
    const Result v = run("--version");
    EXPECT_EQ(v.code, 0);
    EXPECT_EQ(v.out.rfind("simulate (flowarrest) ", 0), 0u);
    // The release and the commit built, so that two builds' records can be told apart:
    // "<major>.<minor>.<patch>+g<12 or more hex digits>[.dirty]" or "+unknown".
    EXPECT_TRUE(is_version_with_commit(v.out.substr(std::string("simulate (flowarrest) ").size())))
        << v.out;
}

TEST_F(SimulateCli, BadInputGivesOneLineExitTwoAndNoFile) {
    const fs::path out = dir_ / "run.h5";
    const fs::path unknown_key = file("unknown.ini", "n = 100\nbogus = 1\n");
    const fs::path bad_value = file("bad.ini", "n = many\n");
    for (const std::string& args : {std::string("--mu-s -0.1"),
                                    std::string("--n 0"),
                                    std::string("--dt 0"),
                                    std::string("--p -1"),
                                    std::string("--width 1.5"),
                                    std::string("--reference sideways"),
                                    std::string("--control sideways"),
                                    std::string("--volume-damping -1"),
                                    std::string("--volume-damping nan"),
                                    std::string("--volume-mass-factor 0"),
                                    std::string("--mass-reference-n -1"),
                                    std::string("--cell-mass-factor -1"),
                                    std::string("--cell-damping inf"),
                                    std::string("--volume-quench maybe"),
                                    std::string("--arrest-rate shear"),
                                    std::string("--volume-quench-count 0"),
                                    std::string("--arrest-criterion eventually"),
                                    std::string("--arrest-criterion sustained --sustain-time 0"),
                                    std::string("--no-such-option 1"),
                                    "--scene " + unknown_key.string(),
                                    "--scene " + bad_value.string(),
                                    "--scene " + (dir_ / "missing.ini").string()}) {
        const Result r = run(kQuick + args + " --out " + out.string());
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
        EXPECT_EQ(r.err.rfind("simulate: error: ", 0), 0u) << r.err;
        EXPECT_TRUE(r.out.empty()) << args;
        EXPECT_FALSE(fs::exists(out)) << args;
    }
    const Result scene = run("--scene " + unknown_key.string());
    EXPECT_NE(scene.err.find("unknown.ini"), std::string::npos);
    EXPECT_NE(scene.err.find("bogus"), std::string::npos);
}

TEST_F(SimulateCli, BlownUpRunExitsOneNamingTheStep) {
    // A pressure 1e4 times the paper's collapses the dilute cell within a few steps at a dt
    // that resolves a contact in 12 steps: the overlap check stops it (measured: step 2).
    const Result r = run("--n 100 --t-max 2000 --dt 0.15 --p 1");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("step "), std::string::npos) << r.err;
}

TEST_F(SimulateCli, TimeStepsThatDoNotResolveAContactAreRefusedOrFlagged) {
    // The lightest pair (D = 0.9 at width 0.1) has a contact of pi / sqrt(k_n / m_eff -
    // gamma_n^2 / 4) = 1.888 tau0. Fewer than 3 steps per contact (dt > 0.629) is refused;
    // at dt = 1 the run used to finish silently with Z = 0.8 and phi = 0.62 (bench/extremes.sh).
    const fs::path out = dir_ / "coarse.h5";
    const Result refused = run("--n 100 --t-max 20 --dt 1 --out " + out.string());
    EXPECT_EQ(refused.code, 2) << refused.err;
    EXPECT_EQ(lines(refused.err), 1) << refused.err;
    EXPECT_NE(refused.err.find("dt = 1 resolves the shortest contact in 1.88"), std::string::npos)
        << refused.err;
    EXPECT_NE(refused.err.find("use dt <= 0.629"), std::string::npos) << refused.err;
    EXPECT_TRUE(refused.out.empty());
    EXPECT_FALSE(fs::exists(out));
    // The smallest spheres set the limit: width 0.4 makes the lightest pair 2.9x lighter.
    EXPECT_EQ(run("--n 100 --t-max 20 --dt 0.5 --width 0.4").code, 2);
    // Between 3 and 10 steps the run goes ahead with one warning line.
    const Result coarse = run("--n 100 --t-max 20 --dt 0.5");
    EXPECT_EQ(coarse.code, 0) << coarse.err;
    EXPECT_EQ(lines(coarse.err), 1) << coarse.err;
    EXPECT_NE(coarse.err.find("warning: dt = 0.5"), std::string::npos) << coarse.err;
    EXPECT_TRUE(run("--n 100 --t-max 20 --dt 0.02").err.empty());
}

TEST_F(SimulateCli, RunawayFlowEndsCensoredWithAWarningAndCannotBeExtended) {
    // Far above mu_c (tau_a = 0.4 p_a, measured mu ~ 0.78) under the fixed reference cell the
    // 200-sphere cell elongates without bound; measured: runaway at t = 2113 (~2 s). Expected:
    // exit 0, a censored record with t_c < t_max, one warning line, a censored run file,
    // and --resume with a later t_max changes nothing.
    const fs::path h5 = dir_ / "runaway.h5";
    const Result r =
        run("--n 200 --mu-s 1 --tau 4e-5 --t-max 1e4 " + kLegacyPk2 + "--out " + h5.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("runaway flow"), std::string::npos) << r.err;
    const auto f = tab_fields(r.out);
    ASSERT_EQ(f.size(), 13u) << r.out;
    EXPECT_EQ(f[5], "0");                        // not arrested
    EXPECT_LT(std::stod(f[6]), std::stod(f[7])); // censored before t_max
    const auto record = flowarrest::sim::read_run_record(h5.string());
    EXPECT_FALSE(record.arrested);
    EXPECT_LT(record.t_c, 1e4);
    const Result again = run("--resume " + h5.string() + " --t-max 2e4");
    EXPECT_EQ(again.code, 0) << again.err;
    // Not integrated on: the same t_c, mu and step count (t_max is the new one).
    const auto g = tab_fields(again.out);
    ASSERT_EQ(g.size(), 13u) << again.out;
    EXPECT_EQ(g[5], "0");
    EXPECT_EQ(g[6], f[6]);
    EXPECT_EQ(g[8], f[8]);
    EXPECT_EQ(g[11], f[11]);
    EXPECT_NE(again.err.find("runaway flow"), std::string::npos) << again.err;
}

TEST_F(SimulateCli, StretchedCellEndsTheRunAndTheLimitIsValidated) {
    // Sheared from the dilute cube, the cell's singular-value ratio passes 1.2 early (measured:
    // at t = 276), while with the default limit 8 the same run reaches t_max = 3000; so with
    // --runaway-stretch 1.2 the run ends early as a runaway. A limit <= 1 is bad input.
    const Result r =
        run("--n 200 --mu-s 1 --tau 2e-5 --t-max 3000 --runaway-stretch 1.2 " + kLegacyPk2);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("runaway flow"), std::string::npos) << r.err;
    const auto f = tab_fields(r.out);
    ASSERT_EQ(f.size(), 13u) << r.out;
    EXPECT_EQ(f[5], "0");
    EXPECT_LT(std::stod(f[6]), 3000.0);
    const Result bad = run("--n 200 --runaway-stretch 1");
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_NE(bad.err.find("runaway_stretch"), std::string::npos) << bad.err;
}

TEST_F(SimulateCli, RecordRunFileAndSeedReproducibility) {
    const fs::path h5 = dir_ / "run.h5";
    const Result a = run(kQuick + "--seed 4 --header --out " + h5.string() + " --timeseries " +
                         (dir_ / "a.tsv").string());
    ASSERT_EQ(a.code, 0) << a.err;
    EXPECT_EQ(lines(a.out), 3); // comment, header, record
    EXPECT_NE(
        a.out.find("mu_s\ttau_a\tp_a\tN\tseed\tarrested\tt_c\tt_max\tmu\tphi\tZ\tsteps\twall_s"),
        std::string::npos);
    ASSERT_TRUE(fs::exists(h5));
    EXPECT_FALSE(fs::exists(h5.string() + ".tmp"));
    const auto record = flowarrest::sim::read_run_record(h5.string());
    EXPECT_EQ(record.n, 100);
    EXPECT_EQ(record.seed, 4u);
    EXPECT_EQ(record.steps, 1000);
    EXPECT_FALSE(record.arrested); // t = 20 is far too early to arrest: censored at t_max
    EXPECT_EQ(record.t_c, 20.0);
    const Result b = run(kQuick + "--seed 4 --timeseries " + (dir_ / "b.tsv").string());
    ASSERT_EQ(b.code, 0);
    EXPECT_EQ(slurp(dir_ / "a.tsv"), slurp(dir_ / "b.tsv")); // bit-identical time series
    const Result c = run(kQuick + "--seed 5 --timeseries " + (dir_ / "c.tsv").string());
    EXPECT_NE(slurp(dir_ / "a.tsv"), slurp(dir_ / "c.tsv"));
    // The same run on one and two threads gives the same bits; 1200 spheres, above the size
    // below which the loops stay on one thread (kMinParallelItems = 1024).
    const std::string big = "--n 1200 --t-max 4 --mu-s 0.5 --seed 4 ";
    const Result one = run(big + "--threads 1 --timeseries " + (dir_ / "one.tsv").string());
    const Result two = run(big + "--threads 2 --timeseries " + (dir_ / "two.tsv").string());
    ASSERT_EQ(one.code, 0);
    ASSERT_EQ(two.code, 0);
    EXPECT_EQ(slurp(dir_ / "one.tsv"), slurp(dir_ / "two.tsv"));
}

TEST_F(SimulateCli, SigtermWritesACheckpointAndResumeFinishesTheSameRun) {
    const std::string args =
        "--n 300 --mu-s 0.5 --tau 2e-5 --t-max 3000 --seed 21 --checkpoint-every 500 ";
    const fs::path h5 = dir_ / "run.h5";
    // Interrupted after about a second, then resumed. The run takes about 2 s on this machine
    // (1500 time units took 1.0 s after the inner list and finished before the signal).
    const std::string cmd = "sh -c '" + std::string(SIMULATE_BIN) + " " + args + "--out " +
                            h5.string() + " > /dev/null 2> " + (dir_ / "term.err").string() +
                            " & pid=$!; sleep 1; kill -TERM $pid; wait $pid; echo $? > " +
                            (dir_ / "code").string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const int code = std::stoi(slurp(dir_ / "code"));
    if (code == 0)
        GTEST_SKIP() << "the run finished before the signal (machine too fast)";
    EXPECT_EQ(code, 3) << slurp(dir_ / "term.err");
    EXPECT_NE(slurp(dir_ / "term.err").find("checkpoint written"), std::string::npos);
    ASSERT_TRUE(fs::exists(h5));
    const Result resumed =
        run("--resume " + h5.string() + " --timeseries " + (dir_ / "resumed.tsv").string());
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    const Result whole = run(args + "--timeseries " + (dir_ / "whole.tsv").string());
    ASSERT_EQ(whole.code, 0);
    EXPECT_EQ(slurp(dir_ / "resumed.tsv"), slurp(dir_ / "whole.tsv"));
    // The record matches except the wall time (last field).
    EXPECT_EQ(resumed.out.substr(0, resumed.out.rfind('\t')),
              whole.out.substr(0, whole.out.rfind('\t')));
    // Parameters cannot change on resume.
    const Result changed = run("--resume " + h5.string() + " --mu-s 0.2");
    EXPECT_EQ(changed.code, 2);
    EXPECT_NE(changed.err.find("--mu-s cannot be combined with --resume"), std::string::npos);
    const Result corrupt = run("--resume " + file("bad.h5", "junk").string());
    EXPECT_EQ(corrupt.code, 2); // a corrupt input file is bad input
    EXPECT_EQ(lines(corrupt.err), 1);
}

TEST_F(SimulateCli, ExtendedXyzDumpHasAFramePerSample) {
    const fs::path xyz = dir_ / "run.xyz";
    const Result r =
        run(kQuick + "--dump " + xyz.string() + " --timeseries " + (dir_ / "ts.tsv").string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(xyz);
    std::string line;
    int frames = 0;
    while (std::getline(in, line)) {
        ASSERT_EQ(line, "100");
        std::getline(in, line);
        EXPECT_EQ(line.rfind("Lattice=\"", 0), 0u);
        EXPECT_NE(line.find("Properties=id:I:1:radius:R:1:pos:R:3:velo:R:3"), std::string::npos);
        for (int k = 0; k < 100; ++k)
            ASSERT_TRUE(std::getline(in, line));
        ++frames;
    }
    // One frame at t = 0 and one per recorded sample after it.
    EXPECT_EQ(frames, lines(slurp(dir_ / "ts.tsv")) - 2);
    EXPECT_FALSE(fs::exists(xyz.string() + ".tmp"));
}

namespace {
// The parameter line (the time series' first line) as name -> value.
std::map<std::string, std::string> parameters_of(const fs::path& series) {
    std::map<std::string, std::string> out;
    std::istringstream line(slurp(series).substr(0, slurp(series).find('\n')));
    for (std::string item; line >> item;)
        if (const auto eq = item.find('='); eq != std::string::npos)
            out[item.substr(0, eq)] = item.substr(eq + 1);
    return out;
}
} // namespace

TEST_F(SimulateCli, PresetsFillWhatNeitherTheSceneNorTheCommandLineGave) {
    const fs::path series = dir_ / "series.tsv";
    // paper: N = 1e4, t_max 2e5, the PRL's cell, threshold 1e-7; the explicit --n and
    // --t-max win.
    ASSERT_EQ(run("--preset paper --n 100 --t-max 10 --timeseries " + series.string()).code, 0);
    auto p = parameters_of(series);
    EXPECT_EQ(p["preset"], "paper");
    EXPECT_EQ(p["n"], "100");
    EXPECT_EQ(p["t_max"], "10");
    EXPECT_EQ(p["gamma_dot_min"], "1e-07");
    EXPECT_EQ(p["control"], "cauchy");
    EXPECT_EQ(p["dt"], "0.02");
    // fast changes dt; a scene's dt wins over it, the command line over both.
    const fs::path scene = file("dt.ini", "dt = 0.03\nn = 100\n");
    const Result fast = run("--preset fast --t-max 10 --n 100 --timeseries " + series.string());
    ASSERT_EQ(fast.code, 0);
    EXPECT_NE(parameters_of(series)["dt"], "0.02");
    EXPECT_EQ(fast.err.find("note"), std::string::npos) << fast.err;
    // A shadowed preset value is used silently no more: one note naming the option.
    const Result shadowed = run("--scene " + scene.string() +
                                " --preset fast --t-max 10 --timeseries " + series.string());
    ASSERT_EQ(shadowed.code, 0);
    EXPECT_EQ(parameters_of(series)["dt"], "0.03");
    EXPECT_NE(shadowed.err.find("note: --preset fast would set --dt;"), std::string::npos)
        << shadowed.err;
    ASSERT_EQ(run("--scene " + scene.string() + " --preset fast --dt 0.01 --t-max 1 --timeseries " +
                  series.string())
                  .code,
              0);
    EXPECT_EQ(parameters_of(series)["dt"], "0.01");
    // No preset: recorded as none.
    ASSERT_EQ(run("--n 100 --t-max 10 --timeseries " + series.string()).code, 0);
    EXPECT_EQ(parameters_of(series)["preset"], "none");
    // An unknown one: one line naming it, exit 2.
    const Result bad = run("--preset quick --n 100");
    EXPECT_EQ(bad.code, 2);
    EXPECT_EQ(lines(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("'quick'"), std::string::npos) << bad.err;
    // --help lists what each sets.
    EXPECT_NE(run("--help").out.find("paper: the PRL's scene"), std::string::npos);
}

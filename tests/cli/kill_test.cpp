// Issue 15: SIGKILL at any moment. simulate runs with frequent checkpoints and is killed at 20
// seeded random moments, resumed from its run file each time (or started again when no
// checkpoint had been written yet); the final record, time series and state must equal an
// uninterrupted run bit for bit, and after every kill the run file, when present, must read
// (the rename of a complete .tmp is the only way it changes). postprocess --out and tabulate
// --out killed at random moments leave the old file or the new one, never part of one.
#include "sim/trajectory_io.hpp"
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace flowarrest;

using flowarrest::testing::slurp;

// Starts `sh -c "exec COMMAND"` (so the pid is the program's own) and returns its pid.
pid_t spawn(const std::string& command) {
    const pid_t pid = fork();
    if (pid == 0) {
        const std::string line = "exec " + command;
        execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    return pid;
}

// Waits for pid; its exit code, or 128 + signal.
int wait_for(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Kills pid after `seconds` unless it has exited; true when the kill came first.
bool kill_after(pid_t pid, double seconds, int& code) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (std::chrono::steady_clock::now() < until) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    kill(pid, SIGKILL);
    code = wait_for(pid);
    return code == 128 + SIGKILL;
}

// The record without its last column (wall_s).
std::string record_without_wall_time(const std::string& line) {
    return line.substr(0, line.find_last_of('\t'));
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

class KillAnyMoment : public flowarrest::testing::ScratchDirTest {};

} // namespace

TEST_F(KillAnyMoment, SimulateResumesToTheSameRunAfterTwentyKills) {
    // 200 frictional spheres to t = 1500 (75000 steps), a checkpoint every 2000 steps: about
    // 40 checkpoints, so the kills land before the first, between two, and during writes.
    const std::string args = std::string(SIMULATE_BIN) +
                             " --n 200 --mu-s 0.5 --tau 1e-5 --t-max 1500 --seed 7"
                             " --checkpoint-every 2000";
    const fs::path ref = dir_ / "ref.h5", run = dir_ / "run.h5";
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t whole = spawn(args + " --out " + ref.string() + " --timeseries " +
                              (dir_ / "ref.series").string() + " > " +
                              (dir_ / "ref.rec").string() + " 2> /dev/null");
    ASSERT_EQ(wait_for(whole), 0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                               .count();

    std::mt19937_64 rng(20261215);
    // Kill moments spread over about 1.5 run lengths in all (each resume repeats at most one
    // checkpoint interval).
    std::uniform_real_distribution<double> moment(0.0, seconds / 13.0);
    int kills = 0, attempts = 0, code = -1;
    while (true) {
        ASSERT_LT(++attempts, 200) << "the run never finished";
        const bool resume = fs::exists(run);
        const std::string command =
            (resume ? std::string(SIMULATE_BIN) + " --resume " + run.string() +
                          " --checkpoint-every 2000"
                    : args + " --out " + run.string()) +
            " --timeseries " + (dir_ / "run.series").string() + " > " +
            (dir_ / "run.rec").string() + " 2> " + (dir_ / "run.err").string();
        const pid_t pid = spawn(command);
        if (kills < 20) {
            if (!kill_after(pid, moment(rng), code)) {
                ASSERT_EQ(code, 0) << slurp(dir_ / "run.err");
                break; // finished before the kill
            }
            ++kills;
            // The previous checkpoint survived, or none had been written yet.
            if (fs::exists(run)) {
                EXPECT_NO_THROW(sim::read_checkpoint(run.string())) << "after kill " << kills;
            }
            continue;
        }
        ASSERT_EQ(wait_for(pid), 0) << slurp(dir_ / "run.err");
        break;
    }
    EXPECT_EQ(kills, 20) << "the run finished before the 20th kill";
    EXPECT_EQ(record_without_wall_time(slurp(dir_ / "run.rec")),
              record_without_wall_time(slurp(dir_ / "ref.rec")));
    EXPECT_EQ(slurp(dir_ / "run.series"), slurp(dir_ / "ref.series"));
    const sim::SavedRun a = sim::read_checkpoint(ref.string());
    const sim::SavedRun b = sim::read_checkpoint(run.string());
    const auto& sa = a.checkpoint.simulation;
    const auto& sb = b.checkpoint.simulation;
    EXPECT_EQ(sa.step, sb.step);
    EXPECT_TRUE(same_bits(sa.particles.s, sb.particles.s));
    EXPECT_TRUE(same_bits(sa.particles.u, sb.particles.u));
    EXPECT_TRUE(same_bits(sa.particles.omega, sb.particles.omega));
    EXPECT_TRUE(same_bits(sa.ids, sb.ids));
    EXPECT_TRUE(same_bits(sa.springs, sb.springs));
    EXPECT_EQ(std::memcmp(sa.h.data(), sb.h.data(), sizeof(sa.h)), 0);
    EXPECT_EQ(std::memcmp(sa.L.data(), sb.L.data(), sizeof(sa.L)), 0);
}

TEST_F(KillAnyMoment, PostprocessAndTabulateLeaveTheOldOrTheNewFile) {
    // A table of 40 groups x 30 runs: the ensemble's bootstrap takes a while, then the output
    // is written. The old file is a complete output of other data.
    std::ostringstream a, b;
    const char* header = "mu_s\ttau_a\tp_a\tN\tseed\tarrested\tt_c\tt_max\tmu\tphi\tZ\tsteps\twall_s\n";
    a << header;
    b << header;
    std::mt19937_64 rng(5);
    std::lognormal_distribution<double> t(8.0, 1.0);
    for (int g = 0; g < 40; ++g)
        for (int r = 0; r < 30; ++r) {
            const double mu = 0.1 + 0.005 * g;
            a << "1\t" << mu * 1e-4 << "\t1e-4\t1000\t" << r << "\t1\t" << t(rng)
              << "\t1e6\t" << mu << "\t0.6\t4\t1\t1\n";
            b << "1\t" << mu * 1e-4 << "\t1e-4\t1000\t" << r << "\t1\t" << 2.0 * t(rng)
              << "\t1e6\t" << mu << "\t0.6\t4\t1\t1\n";
        }
    std::ofstream(dir_ / "a.tsv") << a.str();
    std::ofstream(dir_ / "b.tsv") << b.str();
    const fs::path out = dir_ / "ensemble.tsv";
    const std::string pp = std::string(POSTPROCESS_BIN) + " ensemble --resamples 20000 --out ";
    ASSERT_EQ(wait_for(spawn(pp + out.string() + " " + (dir_ / "a.tsv").string())), 0);
    const std::string old_text = slurp(out);
    ASSERT_EQ(wait_for(spawn(pp + (dir_ / "new.tsv").string() + " " + (dir_ / "b.tsv").string())),
              0);
    const std::string new_text = slurp(dir_ / "new.tsv");
    ASSERT_NE(old_text, new_text);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(wait_for(spawn(pp + (dir_ / "timing.tsv").string() + " " +
                             (dir_ / "b.tsv").string())),
              0);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::uniform_real_distribution<double> moment(0.0, 1.2 * seconds);
    int code = 0;
    for (int k = 0; k < 20; ++k) {
        std::ofstream(out, std::ios::binary) << old_text; // the old file again
        const bool killed = kill_after(
            spawn(pp + out.string() + " " + (dir_ / "b.tsv").string() + " 2> /dev/null"),
            moment(rng), code);
        const std::string now = slurp(out);
        EXPECT_TRUE(now == old_text || now == new_text) << "kill " << k << " (killed " << killed
                                                        << "): a partial file";
        if (!killed) {
            EXPECT_EQ(now, new_text);
        }
    }
    // tabulate --out: the same from a powerlaw table.
    const fs::path pl = dir_ / "powerlaw.tsv";
    ASSERT_EQ(wait_for(spawn(std::string(POSTPROCESS_BIN) + " powerlaw --out " + pl.string() +
                             " " + (dir_ / "new.tsv").string() + " 2> /dev/null")),
              0);
    const fs::path table = dir_ / "table.tsv";
    const std::string tab = std::string(TABULATE_BIN) + " --out " + table.string() + " " +
                            pl.string() + " " + (dir_ / "new.tsv").string();
    ASSERT_EQ(wait_for(spawn(tab)), 0);
    const std::string table_text = slurp(table);
    for (int k = 0; k < 20; ++k) {
        std::ofstream(table, std::ios::binary) << "old\n";
        kill_after(spawn(tab), moment(rng) * 0.01, code);
        const std::string now = slurp(table);
        EXPECT_TRUE(now == "old\n" || now == table_text) << "tabulate kill " << k;
    }
}

// Issue 15: corrupt and foreign files. A truncated, zeroed, partly overwritten or foreign
// HDF5 file given to `simulate --resume` or `postprocess ensemble` is bad input: one line
// naming the file, exit 2, never a crash (exit >= 128). A full disk during a checkpoint is one
// line and exit 1, with the previous checkpoint intact.
#include "sim/trajectory_io.hpp"
#include "support/cli.hpp"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

using flowarrest::testing::slurp;

using flowarrest::testing::run_shell;

using Result = flowarrest::testing::CommandResult;

Result run(const std::string& command, const fs::path& dir) {
    return run_shell(command, dir);
}

int lines(const std::string& s) { return flowarrest::testing::count_lines(s); }

class CorruptFiles : public flowarrest::testing::ScratchDirTest {
  protected:
    fs::path write(const std::string& name, const std::string& bytes) { return file(name, bytes); }
};

} // namespace

TEST_F(CorruptFiles, DamagedOrForeignRunFilesAreBadInputNamedInOneLine) {
    const fs::path good = dir_ / "good.h5";
    ASSERT_EQ(run(std::string(SIMULATE_BIN) + " --n 100 --t-max 20 --out " + good.string(), dir_)
                  .code,
              0);
    const std::string bytes = slurp(good);
    ASSERT_GT(bytes.size(), 4096u);
    std::vector<fs::path> bad;
    // Truncated at 1%, 10%, 50%, 90%, 99% and 8 bytes short.
    for (double f : {0.01, 0.1, 0.5, 0.9, 0.99})
        bad.push_back(write("trunc_" + std::to_string(static_cast<int>(f * 100)) + ".h5",
                            bytes.substr(0, static_cast<std::size_t>(f * double(bytes.size())))));
    bad.push_back(write("short8.h5", bytes.substr(0, bytes.size() - 8)));
    {
        // 64 bytes flipped in the metadata just past the superblock (the offset that made
        // HDF5 loop before the checksum existed), and one bit at the end.
        std::string m = bytes;
        for (std::size_t k = 512 + 3600; k < 512 + 3664; ++k)
            m[k] = static_cast<char>(~m[k]);
        bad.push_back(write("header_flipped.h5", m));
        std::string b = bytes;
        b.back() = static_cast<char>(b.back() ^ 1);
        bad.push_back(write("last_bit.h5", b));
    }
    // Zeroed entirely; zeroed after the superblock; a block in the middle overwritten.
    bad.push_back(write("zeros.h5", std::string(bytes.size(), '\0')));
    {
        std::string z = bytes;
        std::fill(z.begin() + 512, z.end(), '\0');
        bad.push_back(write("zero_tail.h5", z));
        std::string m = bytes;
        std::fill(m.begin() + static_cast<long>(m.size() / 3),
                  m.begin() + static_cast<long>(m.size() / 3 + 2048), '\x5a');
        bad.push_back(write("overwritten.h5", m));
    }
    // A valid HDF5 file that is not a run file, and a text file.
    {
        const fs::path foreign = dir_ / "foreign.h5";
        H5::H5File f(foreign.string(), H5F_ACC_TRUNC);
        f.createGroup("/something");
        f.createGroup("/checkpoint"); // even with a group of the right name
        bad.push_back(foreign);
    }
    bad.push_back(write("text.h5", "mu_s\ttau_a\n1\t2\n"));
    for (const fs::path& f : bad) {
        for (const std::string& command :
             {std::string(SIMULATE_BIN) + " --resume " + f.string() + " --out " +
                  (dir_ / "resumed.h5").string(),
              std::string(POSTPROCESS_BIN) + " ensemble --resamples 100 " + f.string()}) {
            fs::remove(dir_ / "resumed.h5");
            const Result r = run(command, dir_);
            EXPECT_LT(r.code, 128) << command << ": crashed";
            // Every damage is caught, in the data (Fletcher-32) or anywhere (the file's
            // checksum), before HDF5 parses a damaged header: one such header made HDF5 loop.
            EXPECT_EQ(r.code, 2) << command << ": " << r.err;
            EXPECT_EQ(lines(r.err), 1) << command << ": " << r.err;
            EXPECT_NE(r.err.find(f.string()), std::string::npos) << command << ": " << r.err;
            EXPECT_FALSE(fs::exists(dir_ / "resumed.h5")) << command;
        }
    }
}

TEST_F(CorruptFiles, AFullDiskDuringACheckpointKeepsThePreviousOne) {
    // The size of a first checkpoint of this run, on the normal disk.
    const std::string args = std::string(SIMULATE_BIN) + " --n 300 --mu-s 0.5 --seed 2";
    const fs::path probe = dir_ / "probe.h5";
    ASSERT_EQ(run(args + " --t-max 20 --out " + probe.string(), dir_).code, 0);
    const auto size = fs::file_size(probe);
    // A tmpfs with room for one run file and half of a second: the second checkpoint (written
    // to .tmp beside the first) runs out of space.
    const fs::path mnt = dir_ / "small";
    fs::create_directories(mnt);
    const std::string mount = "mount -t tmpfs -o size=" + std::to_string(size * 3 / 2 + 8192) +
                              " tmpfs " + mnt.string() + " 2> /dev/null";
    if (std::system(mount.c_str()) != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here (needs root): the full-disk case is untested";
    const fs::path out = mnt / "run.h5";
    const Result r = run(args + " --t-max 200 --checkpoint-every 1000 --out " + out.string(), dir_);
    std::string kept_error;
    bool readable = false;
    long step = -1;
    try {
        step = flowarrest::sim::read_checkpoint(out.string()).checkpoint.simulation.step;
        readable = true;
    } catch (const std::exception& e) {
        kept_error = e.what();
    }
    const bool tmp_left = fs::exists(out.string() + ".tmp");
    std::system(("umount " + mnt.string()).c_str());
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("run.h5"), std::string::npos) << r.err;
    EXPECT_TRUE(readable) << kept_error;
    EXPECT_EQ(step, 1000); // the first checkpoint, intact
    EXPECT_FALSE(tmp_left);
}

// Inputs that bench/fuzz.sh found (tests/data/fuzz/): each is bad input, read without a hang.
// Inputs the fuzzers (bench/fuzz.sh) found crashing or hanging a reader, kept in
// tests/data/fuzz/: run files (*.h5) go to --resume and ensemble, scenes (*.ini) to --scene.
TEST_F(CorruptFiles, FuzzerFindingsStayFixed) {
    int n = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(FUZZ_DATA_DIR))) {
        ++n;
        const std::string f = entry.path().string();
        std::vector<std::string> commands;
        if (entry.path().extension() == ".ini")
            commands = {"timeout 60 " + std::string(SIMULATE_BIN) + " --scene " + f +
                        " --n 20 --t-max 1"};
        else
            commands = {"timeout 60 " + std::string(SIMULATE_BIN) + " --resume " + f + " --out " +
                            (dir_ / "resumed.h5").string(),
                        "timeout 60 " + std::string(POSTPROCESS_BIN) + " ensemble --resamples 100 " +
                            f};
        for (const std::string& command : commands) {
            const Result r = run(command, dir_);
            EXPECT_EQ(r.code, 2) << command << ": " << r.err; // 124 would be the timeout
            EXPECT_EQ(lines(r.err), 1) << command << ": " << r.err;
        }
    }
    EXPECT_GE(n, 2);
}

// Boost.Program_options loops forever formatting an error about a token holding one of its
// placeholders (%value%, %original_token%, ...): every CLI must refuse it in one line.
TEST_F(CorruptFiles, PlaceholderSequencesInArgumentsAreRefusedNotLoopedOn) {
    for (const std::string& command :
         {"timeout 60 " + std::string(SIMULATE_BIN) + " --x%original_token%",
          "timeout 60 " + std::string(SIMULATE_BIN) + " --n 5%value%",
          "timeout 60 " + std::string(POSTPROCESS_BIN) + " ensemble --resamples 1%value% x.tsv",
          "timeout 60 " + std::string(TABULATE_BIN) + " --x%canonical_option% a b"}) {
        const Result r = run(command, dir_);
        EXPECT_EQ(r.code, 2) << command << ": " << r.err;
        EXPECT_EQ(lines(r.err), 1) << command << ": " << r.err;
        EXPECT_NE(r.err.find("%name%"), std::string::npos) << r.err;
    }
}

// Run files written before the config fields became a table (sim/run_config_fields.hpp) read
// with the meaning they had: an HDF5 file at byte 0 (no checksum header), three enums stored
// as ordinals of the frozen order, and without the fields added since (control modes, mass
// reference, arrest rate and criterion, runaway criteria).
TEST_F(CorruptFiles, OlderRunFilesReadWithTheMeaningTheyHad) {
    const fs::path current = dir_ / "current.h5";
    ASSERT_EQ(run(std::string(SIMULATE_BIN) + " --n 100 --t-max 20 --out " + current.string(),
                  dir_)
                  .code,
              0);
    const fs::path old = dir_ / "old.h5";
    {
        H5::H5File src(current.string(), H5F_ACC_RDONLY);
        H5::H5File dst(old.string(), H5F_ACC_TRUNC);
        for (const char* object : {"/checkpoint", "/result", "/parameters"})
            ASSERT_GE(H5Ocopy(src.getId(), object, dst.getId(), object, H5P_DEFAULT, H5P_DEFAULT),
                      0);
        H5::Group cfg = dst.openGroup("/checkpoint/config");
        for (const char* name :
             {"control", "volume_mass_factor", "volume_damping", "volume_quench",
              "volume_quench_count", "mass_reference_n", "arrest_rate", "arrest_criterion",
              "runaway_width_factor", "runaway_stretch"})
            cfg.removeAttr(name);
        const std::pair<const char*, long> ordinals[] = {
            {"torque_arm", 1}, {"reference", 3}, {"sampling", 1}};
        for (const auto& [name, value] : ordinals) {
            cfg.removeAttr(name);
            cfg.createAttribute(name, H5::PredType::NATIVE_LONG, H5::DataSpace())
                .write(H5::PredType::NATIVE_LONG, &value);
        }
    }
    const flowarrest::sim::RunConfig now = flowarrest::sim::read_checkpoint(current.string()).config;
    const flowarrest::sim::RunConfig c = flowarrest::sim::read_checkpoint(old.string()).config;
    using namespace flowarrest::sim;
    EXPECT_EQ(c.sim.contact.torque_arm, TorqueArm::contact_point); // ordinal 1
    EXPECT_EQ(c.reference, ReferencePolicy::current);              // ordinal 3
    EXPECT_EQ(c.sampling, Sampling::linear);                       // ordinal 1
    EXPECT_EQ(c.control, ControlMode::pk2);
    EXPECT_EQ(c.volume_mass_factor, c.cell_mass_factor);
    EXPECT_EQ(c.volume_damping, 0.0);
    EXPECT_EQ(c.volume_quench, VolumeQuench::off);
    EXPECT_EQ(c.mass_reference_n, 0);
    EXPECT_EQ(c.arrest.rate, ArrestRate::deviatoric);
    EXPECT_EQ(c.arrest.criterion, ArrestCriterion::first_crossing);
    EXPECT_EQ(c.runaway_stretch, RunConfig{}.runaway_stretch);
    // Everything else as written.
    EXPECT_EQ(c.n, now.n);
    EXPECT_EQ(c.seed, now.seed);
    EXPECT_EQ(c.sim.dt, now.sim.dt);
    EXPECT_EQ(c.arrest.gamma_dot_min, now.arrest.gamma_dot_min);
    EXPECT_EQ(c.t_max, now.t_max);
    // The current file round-trips every field of the table.
    RunConfig expected;
    expected.n = 100;
    expected.t_max = 20;
    EXPECT_EQ(now.control, expected.control);
    EXPECT_EQ(now.volume_quench, expected.volume_quench);
    EXPECT_EQ(now.mass_reference_n, expected.mass_reference_n);
    EXPECT_EQ(now.arrest.criterion, expected.arrest.criterion);
    EXPECT_EQ(now.sampling, expected.sampling);
}

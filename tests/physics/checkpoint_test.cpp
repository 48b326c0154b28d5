// A run saved mid-way to its HDF5 file and continued ends bit-identical to an uninterrupted run.
#include "common/errors.hpp"

#include "sim/arrest_run.hpp"
#include "sim/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

using namespace flowarrest::sim;

namespace {

RunConfig small_frictional_run() {
    RunConfig c;
    c.n = 300;
    c.sim.contact.mu_s = 0.5;
    c.tau_a = 2e-5;
    c.t_max = 600.0; // 30000 steps: collapse under way, several rebuilds, flips and sorts
    c.seed = 12;
    c.sim.sort_interval = 500;
    return c;
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

} // namespace

TEST(Checkpoint, ResumedRunIsBitIdenticalToAnUninterruptedOne) {
    const RunConfig config = small_frictional_run();
    ArrestRun whole(config);
    whole.advance();

    ArrestRun first(config);
    long checks = 0;
    first.advance([&] { return ++checks == 13; }, 1000); // pause at step 13000
    ASSERT_FALSE(first.finished());
    const auto path = std::filesystem::temp_directory_path() / "flowarrest_checkpoint_test.h5";
    write_run_file(path.string(), first, {{"note", "test"}}, "test");
    const SavedRun saved = read_checkpoint(path.string());
    std::filesystem::remove(path);
    EXPECT_EQ(saved.config.seed, config.seed);
    ArrestRun resumed(saved.config, saved.checkpoint);
    resumed.advance();

    const SimulationState a = whole.simulation().state();
    const SimulationState b = resumed.simulation().state();
    EXPECT_EQ(a.step, b.step);
    EXPECT_TRUE(same_bits(a.particles.s, b.particles.s));
    EXPECT_TRUE(same_bits(a.particles.u, b.particles.u));
    EXPECT_TRUE(same_bits(a.particles.omega, b.particles.omega));
    EXPECT_TRUE(same_bits(a.particles.force, b.particles.force));
    EXPECT_TRUE(same_bits(a.ids, b.ids));
    EXPECT_EQ(std::memcmp(a.h.data(), b.h.data(), sizeof(Mat3)), 0);
    EXPECT_EQ(std::memcmp(a.L.data(), b.L.data(), sizeof(Mat3)), 0);
    ASSERT_EQ(a.springs.size(), b.springs.size());
    EXPECT_EQ(std::memcmp(a.springs.data(), b.springs.data(),
                          a.springs.size() * sizeof(TangentialSpring)),
              0);
    ASSERT_EQ(whole.samples().size(), resumed.samples().size());
    for (std::size_t k = 0; k < whole.samples().size(); ++k) {
        EXPECT_EQ(whole.samples()[k].t, resumed.samples()[k].t);
        EXPECT_EQ(whole.samples()[k].gamma_dot, resumed.samples()[k].gamma_dot);
        EXPECT_EQ(whole.samples()[k].mu, resumed.samples()[k].mu);
    }
    EXPECT_GT(a.rebuilds, 3);
    EXPECT_EQ(whole.result().mu, resumed.result().mu);
}

TEST(Checkpoint, CensoredRunIsExtendedToALaterTmax) {
    RunConfig config = small_frictional_run();
    config.t_max = 200.0;
    ArrestRun short_run(config);
    short_run.advance();
    ASSERT_TRUE(short_run.finished());
    ASSERT_FALSE(short_run.result().arrested);
    const auto path = std::filesystem::temp_directory_path() / "flowarrest_extend_test.h5";
    write_run_file(path.string(), short_run, {}, "test");
    SavedRun saved = read_checkpoint(path.string());
    std::filesystem::remove(path);
    saved.config.t_max = 400.0;
    ArrestRun extended(saved.config, saved.checkpoint);
    EXPECT_FALSE(extended.finished());
    extended.advance();
    config.t_max = 400.0;
    ArrestRun direct(config);
    direct.advance();
    // The same trajectory: only the extra sample at the first t_max differs in the series.
    EXPECT_EQ(extended.result().steps, direct.result().steps);
    EXPECT_EQ(extended.result().mu, direct.result().mu);
    EXPECT_EQ(extended.result().phi, direct.result().phi);
    EXPECT_TRUE(same_bits(extended.simulation().state().particles.u,
                          direct.simulation().state().particles.u));
}

TEST(Checkpoint, CorruptOrForeignFilesAreIoErrors) {
    const auto path = std::filesystem::temp_directory_path() / "flowarrest_not_hdf5.h5";
    { std::ofstream(path) << "not hdf5\n"; }
    EXPECT_THROW(read_checkpoint(path.string()), flowarrest::IoError);
    std::filesystem::remove(path);
    EXPECT_THROW(read_checkpoint("/nonexistent/run.h5"), flowarrest::IoError);
}

// A run saved mid-way to its HDF5 file and continued ends bit-identical to an uninterrupted run.
#include "common/errors.hpp"
#include "support/scenes.hpp"

#include "sim/arrest_run.hpp"
#include "sim/checkpoint_fields.hpp"
#include "sim/trajectory_io.hpp"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <iterator>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>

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

namespace {
// Saves `config` mid-way, resumes it from the file, and compares with an uninterrupted run.
void expect_bit_identical_resume(const RunConfig& config) {
    ArrestRun whole(config);
    whole.advance();

    ArrestRun first(config);
    long checks = 0;
    first.advance([&] { return ++checks == 13; }, 1000); // pause at step 13000
    ASSERT_FALSE(first.finished());
    // One file per test: ctest runs the tests of this binary side by side.
    const auto path = std::filesystem::temp_directory_path() /
                      (std::string("flowarrest_checkpoint_test_") +
                       ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".h5");
    write_run_file(path.string(), first, {{"note", "test"}}, "test");
    const SavedRun saved = read_checkpoint(path.string());
    std::filesystem::remove(path);
    EXPECT_EQ(saved.config.seed, config.seed);
    EXPECT_EQ(saved.config.control, config.control);
    EXPECT_EQ(saved.config.volume_quench, config.volume_quench);
    EXPECT_EQ(saved.config.volume_mass_factor, config.volume_mass_factor);
    EXPECT_EQ(saved.config.volume_damping, config.volume_damping);
    EXPECT_EQ(saved.config.mass_reference_n, config.mass_reference_n);
    EXPECT_EQ(saved.config.runaway_width_factor, config.runaway_width_factor);
    EXPECT_EQ(saved.config.runaway_stretch, config.runaway_stretch);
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
} // namespace

TEST(Checkpoint, ResumedRunIsBitIdenticalToAnUninterruptedOne) {
    expect_bit_identical_resume(small_frictional_run());
}

// With the inner list the saved state holds the full list and its springs; the resumed run
// filters its inner list anew, at other steps than the uninterrupted one, and must not differ.
TEST(Checkpoint, ResumeWithTheInnerListIsBitIdentical) {
    RunConfig c = small_frictional_run();
    c.sim.inner_skin = 0.03;
    expect_bit_identical_resume(c);
}

TEST(Checkpoint, ResumeIsBitIdenticalInEveryControlMode) {
    {
        RunConfig legacy = small_frictional_run();
        flowarrest::testing::use_legacy_pk2_cell(legacy);
        SCOPED_TRACE("legacy pk2");
        expect_bit_identical_resume(legacy);
    }
    for (auto mode : {ControlMode::pk2, ControlMode::cauchy, ControlMode::mixed}) {
        RunConfig c = small_frictional_run();
        c.control = mode;
        c.volume_quench = VolumeQuench::first;
        c.volume_mass_factor = 3.0;
        c.volume_damping = 0.001;
        c.mass_reference_n = 700; // neither the default nor the run's N
        c.runaway_width_factor = 2.3; // not the defaults: they must be read back, not assumed
        c.runaway_stretch = 9.0;
        SCOPED_TRACE(to_string(mode));
        expect_bit_identical_resume(c);
    }
}

TEST(Checkpoint, RunFilesWithoutAControlModeReadAsPk2) {
    // Run files written before the control modes existed have no "control" attribute.
    RunConfig c = small_frictional_run();
    c.t_max = 20.0;
    ArrestRun run(c);
    run.advance();
    const auto path = std::filesystem::temp_directory_path() / "flowarrest_old_file_test.h5";
    write_run_file(path.string(), run, {}, "test");
    {
        H5::H5File f(path.string(), H5F_ACC_RDWR);
        H5::Group g = f.openGroup("/checkpoint/config");
        for (const char* name : {"control", "volume_mass_factor", "volume_damping", "volume_quench",
                                 "arrest_rate", "arrest_criterion", "mass_reference_n"})
            g.removeAttr(name);
    }
    {
        // The edit above changed the bytes: write the file's checksum header again (the
        // format of trajectory_io.cpp: FNV-1a 64 of everything after the 512-byte user block),
        // or it would (rightly) read as damage.
        std::ifstream in(path, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        in.close();
        std::uint64_t h = 14695981039346656037ull;
        for (std::size_t k = 512; k < bytes.size(); ++k) {
            h ^= static_cast<unsigned char>(bytes[k]);
            h *= 1099511628211ull;
        }
        char header[96];
        const int n = std::snprintf(header, sizeof header, "flowarrest run file\nfnv1a64 %016llx\n",
                                    static_cast<unsigned long long>(h));
        std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
        f.write(header, n);
    }
    const SavedRun saved = read_checkpoint(path.string());
    std::filesystem::remove(path);
    EXPECT_EQ(saved.config.control, ControlMode::pk2);
    EXPECT_EQ(saved.config.volume_quench, VolumeQuench::off);
    EXPECT_EQ(saved.config.volume_mass_factor, saved.config.cell_mass_factor);
    EXPECT_EQ(saved.config.mass_reference_n, 0); // the masses of the run's own N, as then
    EXPECT_EQ(saved.config.arrest.rate, ArrestRate::deviatoric);
    EXPECT_EQ(saved.config.arrest.criterion, ArrestCriterion::first_crossing);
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

// Issue 16: every RunConfig field survives the run file, each set away from its default (a
// field written as its default, or not at all, would pass unnoticed otherwise). Enums are
// stored by name. The size check fails when a field is added to RunConfig, SimulationParams,
// ContactParams or ArrestParams: serialise it (sim/run_config_fields.hpp), add it here, then update
// the size (x86-64, g++).
TEST(Checkpoint, EveryConfigurationFieldRoundTripsThroughTheRunFile) {
    RunConfig c;
    c.n = 123;
    c.width = 0.07;
    c.phi0 = 0.06;
    c.seed = 99;
    auto& ct = c.sim.contact;
    ct.k_n = 1.5;
    ct.k_t = 0.4;
    ct.gamma_n = 0.2;
    ct.gamma_t = 0.09;
    ct.mu_s = 0.7;
    ct.torque_arm = TorqueArm::contact_point;
    c.sim.dt = 0.015;
    c.sim.skin = 0.25;
    c.sim.inner_skin = 0.03;
    c.sim.drag = 0.001;
    c.sim.max_overlap_ratio = 0.15;
    c.sim.finite_check_interval = 50;
    c.sim.sort_interval = 500;
    c.p_a = 2e-4;
    c.tau_a = 3e-5;
    c.cell_mass_factor = 0.4;
    c.cell_damping = 0.002;
    c.reference = ReferencePolicy::reset_every;
    c.reference_reset_interval = 700;
    c.control = ControlMode::cauchy;
    c.volume_mass_factor = 0.02;
    c.volume_damping = 0.003;
    c.volume_quench = VolumeQuench::always;
    c.volume_quench_count = 3;
    c.mass_reference_n = 800;
    c.t_max = 30.0;
    c.hold_time = 5.0;
    c.arrest = {.gamma_dot_min = 2e-7,
                .mobile_gamma_dot = 2e-6,
                .mobile_phi = 0.45,
                .sustain_time = 50.0,
                .rate = ArrestRate::full,
                .criterion = ArrestCriterion::sustained};
    c.sampling = Sampling::linear;
    c.samples_per_decade = 10.0;
    c.sample_interval = 5.0;
    c.mu_window = 20.0;
    c.mu_every = 5;
    c.runaway_width_factor = 2.5;
    c.runaway_stretch = 7.0;
    c.preset = "fast";
    ArrestRun run(c);
    run.advance([] { return true; }, 10); // one pause: a checkpoint of a run under way
    const auto path = std::filesystem::temp_directory_path() / "flowarrest_fields_test.h5";
    write_run_file(path.string(), run, {}, "test");
    const RunConfig r = read_checkpoint(path.string()).config;
    {
        H5::H5File f(path.string(), H5F_ACC_RDONLY);
        H5::Group g = f.openGroup("/checkpoint/config");
        for (const char* name : {"reference", "torque_arm", "sampling", "control", "volume_quench",
                                 "arrest_rate", "arrest_criterion"})
            EXPECT_EQ(g.openAttribute(name).getTypeClass(), H5T_STRING) << name;
    }
    std::filesystem::remove(path);
    EXPECT_EQ(r.n, c.n);
    EXPECT_EQ(r.width, c.width);
    EXPECT_EQ(r.phi0, c.phi0);
    EXPECT_EQ(r.seed, c.seed);
    EXPECT_EQ(r.sim.contact.k_n, ct.k_n);
    EXPECT_EQ(r.sim.contact.k_t, ct.k_t);
    EXPECT_EQ(r.sim.contact.gamma_n, ct.gamma_n);
    EXPECT_EQ(r.sim.contact.gamma_t, ct.gamma_t);
    EXPECT_EQ(r.sim.contact.mu_s, ct.mu_s);
    EXPECT_EQ(r.sim.contact.torque_arm, ct.torque_arm);
    EXPECT_EQ(r.sim.dt, c.sim.dt);
    EXPECT_EQ(r.sim.skin, c.sim.skin);
    EXPECT_EQ(r.sim.inner_skin, c.sim.inner_skin);
    EXPECT_EQ(r.sim.drag, c.sim.drag);
    EXPECT_EQ(r.sim.max_overlap_ratio, c.sim.max_overlap_ratio);
    EXPECT_EQ(r.sim.finite_check_interval, c.sim.finite_check_interval);
    EXPECT_EQ(r.sim.sort_interval, c.sim.sort_interval);
    EXPECT_EQ(r.p_a, c.p_a);
    EXPECT_EQ(r.tau_a, c.tau_a);
    EXPECT_EQ(r.cell_mass_factor, c.cell_mass_factor);
    EXPECT_EQ(r.cell_damping, c.cell_damping);
    EXPECT_EQ(r.reference, c.reference);
    EXPECT_EQ(r.reference_reset_interval, c.reference_reset_interval);
    EXPECT_EQ(r.control, c.control);
    EXPECT_EQ(r.volume_mass_factor, c.volume_mass_factor);
    EXPECT_EQ(r.volume_damping, c.volume_damping);
    EXPECT_EQ(r.volume_quench, c.volume_quench);
    EXPECT_EQ(r.volume_quench_count, c.volume_quench_count);
    EXPECT_EQ(r.mass_reference_n, c.mass_reference_n);
    EXPECT_EQ(r.t_max, c.t_max);
    EXPECT_EQ(r.hold_time, c.hold_time);
    EXPECT_EQ(r.arrest.gamma_dot_min, c.arrest.gamma_dot_min);
    EXPECT_EQ(r.arrest.mobile_gamma_dot, c.arrest.mobile_gamma_dot);
    EXPECT_EQ(r.arrest.mobile_phi, c.arrest.mobile_phi);
    EXPECT_EQ(r.arrest.sustain_time, c.arrest.sustain_time);
    EXPECT_EQ(r.arrest.rate, c.arrest.rate);
    EXPECT_EQ(r.arrest.criterion, c.arrest.criterion);
    EXPECT_EQ(r.sampling, c.sampling);
    EXPECT_EQ(r.samples_per_decade, c.samples_per_decade);
    EXPECT_EQ(r.sample_interval, c.sample_interval);
    EXPECT_EQ(r.mu_window, c.mu_window);
    EXPECT_EQ(r.mu_every, c.mu_every);
    EXPECT_EQ(r.runaway_width_factor, c.runaway_width_factor);
    EXPECT_EQ(r.runaway_stretch, c.runaway_stretch);
    EXPECT_EQ(r.preset, c.preset);
    EXPECT_EQ(sizeof(RunConfig), 376u) << "RunConfig changed: serialise the new field and add it "
                                          "to this test";
}

namespace {

// Moves every value of a checkpoint field away from what the run produced (k makes each
// field's change different), keeping the lengths the reader checks against each other.
template <class T> void perturb(T& v, int k) {
    using V = std::decay_t<T>;
    if constexpr (std::is_same_v<V, double>)
        v += k + 0.25;
    else if constexpr (std::is_same_v<V, bool>)
        v = !v;
    else if constexpr (std::is_integral_v<V>)
        v += k;
    else if constexpr (std::is_same_v<V, Mat3>)
        v(0, 1) += k + 0.5;
    else if constexpr (std::is_same_v<V, std::vector<RunSample>>) {
        RunSample extra{};
        extra.h = extra.cauchy = extra.pk2 = Mat3::Identity();
        v.push_back(extra);
        for (auto& e : v) {
            e.t += k;
            e.ke_rotational += k;
            e.pk2(2, 2) += k;
        }
    } else if constexpr (std::is_same_v<V, std::deque<std::pair<double, double>>>)
        v.emplace_back(k, k + 0.5);
    else
        for (auto& e : v) {
            if constexpr (std::is_same_v<typename V::value_type, TangentialSpring>)
                e.xi[2] += k;
            else if constexpr (std::is_same_v<typename V::value_type, Vec3>)
                e[1] += k;
            else
                e = static_cast<typename V::value_type>(e + k);
        }
}

void text_of(std::ostream& out, double v) { out << std::hexfloat << v << ' '; }
void text_of(std::ostream& out, const Mat3& m) {
    for (int a = 0; a < 9; ++a)
        text_of(out, m.data()[a]);
}
void text_of(std::ostream& out, const Vec3& x) {
    for (int a = 0; a < 3; ++a)
        text_of(out, x[a]);
}
void text_of(std::ostream& out, const TangentialSpring& s) { text_of(out, s.xi); }
void text_of(std::ostream& out, const std::pair<double, double>& p) {
    text_of(out, p.first);
    text_of(out, p.second);
}
void text_of(std::ostream& out, const RunSample& s) {
    for (double v : {s.t, s.gamma_dot, s.volumetric_rate, s.gamma_dot_full, s.phi, s.p, s.tau, s.mu,
                     s.Z, s.sliding_fraction, s.ke_translational, s.ke_rotational})
        text_of(out, v);
    text_of(out, s.h);
    text_of(out, s.cauchy);
    text_of(out, s.pk2);
}
template <class T> void text_of(std::ostream& out, const T& v) {
    if constexpr (std::is_integral_v<T>)
        out << static_cast<long long>(v) << ' ';
    else
        for (const auto& e : v)
            text_of(out, e);
}

// Field name -> its exact value as text (doubles in hex).
std::vector<std::pair<std::string, std::string>> fields_of(const RunCheckpoint& cp) {
    std::vector<std::pair<std::string, std::string>> out;
    visit_checkpoint_fields(cp, [&](const char* name, const auto& v, Stored) {
        std::ostringstream text;
        text_of(text, v);
        out.emplace_back(name, text.str());
    });
    return out;
}

} // namespace

// Issue 16: every field of the checkpoint list (sim/checkpoint_fields.hpp) survives the file
// bit for bit, each moved away from what the run produced first (a field not written or not
// read back would then differ). The size checks fail when a state struct gains a member:
// add it to the list, then update the sizes (x86-64, g++).
TEST(Checkpoint, EveryStateFieldRoundTripsThroughTheRunFile) {
    RunConfig c = small_frictional_run();
    c.t_max = 40.0;
    ArrestRun run(c);
    run.advance([] { return true; }, 1500); // a dense enough state to have contacts
    const RunCheckpoint original = run.checkpoint();
    ASSERT_FALSE(original.simulation.springs.empty());
    RunCheckpoint changed = original;
    int k = 0;
    visit_checkpoint_fields(changed, [&](const char*, auto& v, Stored) { perturb(v, ++k); });
    const auto before = fields_of(original), after = fields_of(changed);
    ASSERT_EQ(before.size(), after.size());
    for (std::size_t f = 0; f < before.size(); ++f)
        EXPECT_NE(before[f].second, after[f].second) << before[f].first << " was not perturbed";

    const auto path = std::filesystem::temp_directory_path() / "flowarrest_state_fields_test.h5";
    write_checkpoint_file(path.string(), c, changed);
    const SavedRun back = read_checkpoint(path.string());
    std::filesystem::remove(path);
    const auto read = fields_of(back.checkpoint);
    ASSERT_EQ(read.size(), after.size());
    for (std::size_t f = 0; f < read.size(); ++f)
        EXPECT_EQ(read[f].second, after[f].second) << read[f].first << " did not round-trip";
    EXPECT_EQ(back.config.seed, c.seed);

    EXPECT_EQ(sizeof(Particles), 240u) << "Particles changed: add the field to checkpoint_fields";
    EXPECT_EQ(sizeof(NeighborState), 304u) << "NeighborState changed: see checkpoint_fields";
    EXPECT_EQ(sizeof(ForceSums), 112u) << "ForceSums changed: see checkpoint_fields";
    EXPECT_EQ(sizeof(SimulationState), 880u) << "SimulationState changed: see checkpoint_fields";
    EXPECT_EQ(sizeof(ArrestDetector::State), 32u) << "detector changed: see checkpoint_fields";
    EXPECT_EQ(sizeof(RunProgress), 144u) << "RunProgress changed: see checkpoint_fields";
    EXPECT_EQ(sizeof(RunCheckpoint), 1144u) << "RunCheckpoint changed: see checkpoint_fields";
}

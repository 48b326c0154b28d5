#pragma once
// arrest_run: the paper's protocol as one object. A dilute random packing (phi0) in a cubic
// cell under the applied stress S = p_a I + tau_a (e_x e_y^T + e_y e_x^T), driven by the
// Parrinello-Rahman cell, run until arrest (gamma_dot < gamma_dot_min, then an optional hold)
// or until t_max (right-censored). Samples a time series on a linear or logarithmic grid.
#include "sim/arrest.hpp"
#include "sim/cell_dynamics.hpp"
#include "sim/simulation.hpp"

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flowarrest::sim {

enum class Sampling { logarithmic, linear };
const char* to_string(Sampling s); // "logarithmic" or "linear"

struct RunConfig {
    long n = 1000;          // particles
    double width = 0.1;     // polydispersity: diameters in [(1-w) d, (1+w) d]
    double phi0 = 0.05;     // initial packing fraction (PRL)
    std::uint64_t seed = 1; // positions and diameters
    // The preset simulate resolved the other values from (none, fast, default, paper): a
    // record of where they came from, not read by the run.
    std::string preset = "none";
    SimulationParams sim;   // contact model, dt, skin, ...
    double p_a = 1e-4;      // applied pressure, k_n/d (PRL)
    double tau_a = 0.0;     // applied shear stress S_xy, k_n/d
    // The cell (docs/simulate.md, "Choosing the stress control"): mixed control, a shear mass
    // W = 0.3 N m l^2 and a volume mass W_v = 0.01 N m l^2 quenched twice, l = (N pi <D^3> /
    // (6 x 0.6))^(1/3) the edge of the jammed cell.
    double cell_mass_factor = 0.3;                      // W = factor N m l^2
    double cell_damping = 0.0;                          // 1/tau0
    ReferencePolicy reference = ReferencePolicy::fixed; // PK2 reference (control = pk2)
    long reference_reset_interval = 1000;
    ControlMode control = ControlMode::mixed; // which cell components respond, and how
    double volume_mass_factor = 0.01;         // mass of the isotropic cell mode, units N m l^2
    double volume_damping = 0.0; // drag on the volume mode only (after the quench), 1/tau0
    VolumeQuench volume_quench = VolumeQuench::first; // FIRE power test on the volume mode
    long volume_quench_count = 2; // overshoots quenched under first (the collapse and its bounce)
    // The length in the masses' unit N m l^2 is the jammed edge of this many particles, so the
    // masses grow as N and the cell's response and damping times do not depend on N (LAMMPS
    // fix nh: W = N kT / omega_p^2). 0: the run's own N, masses ~ N^(5/3), whose volume mode
    // rings for > 4e4 tau0 at N = 1e4 (docs/simulate.md). At N = mass_reference_n the two agree.
    long mass_reference_n = 1000;
    double t_max = 2e5;           // tau0 (PRL: 1e7 steps of 0.02)
    double hold_time = 0.0;       // tau0 to keep integrating after t_c (0: stop at t_c)
    // Under mixed control gamma_dot is |L_xy| alone, which passes through zero when the tilt
    // reverses: below the threshold must hold for sustain_time (docs/simulate.md, "Arrest
    // under mixed control"). The full rate would add the volume mode, which rings on after
    // arrest above 1e-7 at N = 1000 (measured), so the deviatoric rate stays the default.
    ArrestParams arrest{.rate = ArrestRate::deviatoric, .criterion = ArrestCriterion::sustained};
    Sampling sampling = Sampling::logarithmic;
    double samples_per_decade = 20.0; // logarithmic sampling, from t = 1 tau0
    double sample_interval = 100.0;   // linear sampling, tau0
    double mu_window = 100.0;         // tau0: mu of a run = mean of mu over this window before t_c
    long mu_every = 10;               // steps between the mu samples of that window
    // Under PK2 control with a fixed reference cell a flowing sample has no steady state: the
    // cell elongates without bound (docs/simulate.md). The run ends, censored ("runaway"),
    // when the cell's smallest perpendicular width falls below this multiple of the neighbour
    // listing range (the list needs > 2; a step changes the width by far less than 10%).
    double runaway_width_factor = 2.2;
    // ...or when the cell's shape is stretched beyond this ratio of the largest to smallest
    // singular value of h (a cube is 1). Arrested states of the laptop runs reached at most
    // 4.3; runaway flows 9-72, and past ~25 the cell can blow up within 50 tau0 (N = 1000).
    double runaway_stretch = 8.0;
    std::vector<std::string> validate() const;
    // Valid but doubtful settings, one line each (simulate prints them as warnings).
    std::vector<std::string> warnings() const;
};

// Time steps per contact of the lightest pair (the shortest contact_duration); validate
// refuses fewer than kMinStepsPerContact, warnings() flags fewer than kFewStepsPerContact
// (docs/speed-accuracy.md: measured where the packing stops being resolved).
double steps_per_shortest_contact(const RunConfig& config);
inline constexpr double kMinStepsPerContact = 3.0;
inline constexpr double kFewStepsPerContact = 10.0;

struct RunSample {
    double t, gamma_dot, volumetric_rate, gamma_dot_full, phi, p, tau, mu, Z, sliding_fraction;
    double ke_translational, ke_rotational;
    Mat3 h, cauchy, pk2;
};

struct RunResult {
    bool arrested = false;
    double t_c = 0;                 // arrest time (valid when arrested)
    double t_c_sustained = -1;      // first t below threshold for sustain_time; -1 if not seen
    double t_c_first_crossing = -1; // first t below threshold (the PRL's t_c); -1 if not seen
    double t_end = 0;               // time reached
    bool runaway = false;           // ended early, censored: the flowing cell became too thin
    double t_max = 0;
    long steps = 0;
    double mu = 0, phi = 0, Z = 0; // at arrest (mu: window mean) or at the end
    double mu_window_used = 0;     // the time span the mu mean covered
    double wall_seconds = 0;
};

// What an ArrestRun has recorded and decided so far (beside the simulation, the cell driver
// and the detector, which keep their own state): held as one member, so that a checkpoint
// copies it whole.
struct RunProgress {
    std::vector<RunSample> samples;
    std::deque<std::pair<double, double>> mu_history; // (t, mu) over the last mu_window
    long sample_index = 0;
    bool finished = false;
    bool runaway = false; // ended early, censored: the flowing cell became too thin
    double wall_seconds = 0, mu_at_arrest = 0, mu_window_used = 0;
};

// Everything an ArrestRun needs to continue bit for bit.
struct RunCheckpoint {
    SimulationState simulation;
    Mat3 reference_cell = Mat3::Identity();
    long half_kicks = 0;
    long quench_remaining = 0; // overshoots the driver's volume quench may still stop
    ArrestDetector::State detector;
    RunProgress progress;
};

class ArrestRun {
  public:
    explicit ArrestRun(const RunConfig& config);
    // Continues a checkpointed run (config.t_max may be larger, to extend a censored run).
    ArrestRun(const RunConfig& config, const RunCheckpoint& checkpoint);
    RunCheckpoint checkpoint() const;

    // Advances until the run is finished or pause() returns true (asked every
    // pause_check_steps steps, e.g. for checkpoints or signals). Returns finished().
    bool advance(const std::function<bool()>& pause = nullptr, long pause_check_steps = 1000);
    bool finished() const { return progress_.finished; }
    // Extends a finished censored run to a later t_max.
    void extend(double t_max);

    RunResult result() const;
    const std::vector<RunSample>& samples() const { return progress_.samples; }
    const RunConfig& config() const { return config_; }
    const Simulation& simulation() const { return *sim_; }
    // Which contact kernel runs (the same bits either way; for tests and benchmarks).
    void set_force_kernel(ForceKernel kernel) { sim_->set_force_kernel(kernel); }
    const ParrinelloRahman& cell_driver() const { return *driver_; }
    const ArrestDetector& detector() const { return detector_; }

    static double cell_mass(const RunConfig& config);   // W of the shear (non-volume) modes
    static double volume_mass(const RunConfig& config); // W_v of the volume mode
    static CellDynamicsParams cell_dynamics_params(const RunConfig& config);
    // Called after every time-series sample is recorded (for trajectory dumps).
    void set_sample_observer(std::function<void(const ArrestRun&)> observer) {
        observer_ = std::move(observer);
    }

  private:
    RunSample sample_now() const;
    void record_sample();
    double next_sample_time() const;
    double mu_history_span() const; // how far back the (t, mu) history reaches
    // Mean mu over the window ending at t_end and the span it covered (-1: no samples).
    std::pair<double, double> mu_window_mean(double t_end) const;

    RunConfig config_;
    std::unique_ptr<Simulation> sim_;
    const ParrinelloRahman* driver_ = nullptr; // owned by sim_
    ArrestDetector detector_;
    RunProgress progress_;
    double solid_volume_ = 0; // constant: phi = solid_volume_ / V
    std::function<void(const ArrestRun&)> observer_;
};

} // namespace flowarrest::sim

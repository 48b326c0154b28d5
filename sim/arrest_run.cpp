#include "sim/arrest_run.hpp"

#include "common/errors.hpp"

#include "sim/observables.hpp"
#include "sim/preparation.hpp"

#include <Eigen/Eigenvalues>
#include <omp.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace flowarrest::sim {

namespace {
// Reduced mass of two of the smallest spheres: masses are D^3 / <D^3> (mean mass 1).
double lightest_pair_mass(double width) {
    return 0.5 * std::pow(1.0 - width, 3) / mean_cubed_diameter(width);
}
} // namespace

double steps_per_shortest_contact(const RunConfig& config) {
    return contact_duration(config.sim.contact, lightest_pair_mass(config.width)) / config.sim.dt;
}

std::vector<std::string> RunConfig::warnings() const {
    std::vector<std::string> out;
    const double steps = steps_per_shortest_contact(*this);
    if (steps < kFewStepsPerContact) {
        std::ostringstream msg;
        msg << "dt = " << sim.dt << " resolves the shortest contact in only " << steps
            << " steps (fewer than " << kFewStepsPerContact
            << "); the accuracy there is not measured (docs/speed-accuracy.md)";
        out.push_back(msg.str());
    }
    return out;
}

std::vector<std::string> RunConfig::validate() const {
    auto problems = PolydispersityParams{n, width, 1.0}.validate();
    for (auto& p : sim.validate())
        problems.push_back(p);
    for (auto& p : arrest.validate())
        problems.push_back(p);
    if (!(phi0 > 0.0 && phi0 <= 0.3))
        problems.push_back(must_be("phi0", phi0, "in (0, 0.3] (random insertion)"));
    if (!(std::isfinite(p_a) && p_a > 0.0))
        problems.push_back(must_be("p_a", p_a, "> 0"));
    if (!std::isfinite(tau_a))
        problems.push_back(must_be("tau_a", tau_a, "finite"));
    if (!(std::isfinite(cell_mass_factor) && cell_mass_factor > 0.0))
        problems.push_back(must_be("cell_mass_factor", cell_mass_factor, "> 0"));
    if (!(std::isfinite(cell_damping) && cell_damping >= 0.0))
        problems.push_back(must_be("cell_damping", cell_damping, ">= 0"));
    if (mass_reference_n < 0)
        problems.push_back(
            must_be("mass_reference_n", static_cast<double>(mass_reference_n), ">= 0"));
    if (!(std::isfinite(volume_mass_factor) && volume_mass_factor > 0.0))
        problems.push_back(must_be("volume_mass_factor", volume_mass_factor, "> 0"));
    if (!(std::isfinite(volume_damping) && volume_damping >= 0.0))
        problems.push_back(must_be("volume_damping", volume_damping, ">= 0"));
    if (volume_quench_count < 1)
        problems.push_back(
            must_be("volume_quench_count", static_cast<double>(volume_quench_count), ">= 1"));
    if (!(std::isfinite(t_max) && t_max > 0.0))
        problems.push_back(must_be("t_max", t_max, "> 0"));
    if (!(std::isfinite(runaway_width_factor) && runaway_width_factor > 2.0))
        problems.push_back(must_be("runaway_width_factor", runaway_width_factor,
                                   "> 2 (the neighbour list needs a width above twice its range)"));
    if (!(std::isfinite(runaway_stretch) && runaway_stretch > 1.0))
        problems.push_back(must_be("runaway_stretch", runaway_stretch, "> 1"));
    if (!(std::isfinite(hold_time) && hold_time >= 0.0))
        problems.push_back(must_be("hold_time", hold_time, ">= 0"));
    if (!(samples_per_decade > 0.0 && std::isfinite(samples_per_decade)))
        problems.push_back(must_be("samples_per_decade", samples_per_decade, "> 0"));
    if (!(sample_interval > 0.0 && std::isfinite(sample_interval)))
        problems.push_back(must_be("sample_interval", sample_interval, "> 0"));
    if (!(mu_window >= 0.0 && std::isfinite(mu_window)))
        problems.push_back(must_be("mu_window", mu_window, ">= 0"));
    if (mu_every < 1)
        problems.push_back(must_be("mu_every", static_cast<double>(mu_every), ">= 1"));
    if (problems.empty() && steps_per_shortest_contact(*this) < kMinStepsPerContact) {
        std::ostringstream msg;
        msg << "dt = " << sim.dt << " resolves the shortest contact in "
            << steps_per_shortest_contact(*this) << " steps, fewer than " << kMinStepsPerContact
            << " (contacts pass unresolved and the packing is wrong, docs/speed-accuracy.md); "
               "use dt <= "
            << contact_duration(sim.contact, lightest_pair_mass(width)) / kMinStepsPerContact;
        problems.push_back(msg.str());
    }
    return problems;
}

const char* to_string(Sampling s) { return s == Sampling::linear ? "linear" : "logarithmic"; }

namespace {
// docs/method.md section 4.4: masses in units of N m l^2 with l the edge of the jammed cell (phi ~ 0.6) of
// mass_reference_n particles (of N itself when that is 0: a factor 1 then responds on the
// acoustic crossing time of the sample, which grows as N^(1/3)).
double mass_in_cell_units(const RunConfig& c, double factor) {
    const double nd = static_cast<double>(c.n);
    const double n_edge = c.mass_reference_n > 0 ? static_cast<double>(c.mass_reference_n) : nd;
    const double edge =
        std::cbrt(n_edge * std::numbers::pi / 6.0 * mean_cubed_diameter(c.width) / 0.6);
    return factor * nd * edge * edge;
}
} // namespace

double ArrestRun::cell_mass(const RunConfig& c) {
    return mass_in_cell_units(c, c.cell_mass_factor);
}

double ArrestRun::volume_mass(const RunConfig& c) {
    return mass_in_cell_units(c, c.volume_mass_factor);
}

CellDynamicsParams ArrestRun::cell_dynamics_params(const RunConfig& c) {
    CellDynamicsParams cp;
    cp.applied_stress = CellDynamicsParams::paper_stress(c.p_a, c.tau_a);
    cp.mass_w = cell_mass(c);
    cp.damping = c.cell_damping;
    cp.reference = c.reference;
    cp.reset_interval = c.reference_reset_interval;
    cp.control = c.control;
    cp.volume_mass_w = volume_mass(c);
    cp.volume_damping = c.volume_damping;
    cp.volume_quench = c.volume_quench;
    cp.volume_quench_count = c.volume_quench_count;
    return cp;
}

ArrestRun::ArrestRun(const RunConfig& config) : config_(config), detector_(config.arrest) {
    throw_if_invalid(config_.validate());
    Particles p = make_polydisperse({config_.n, config_.width, 1.0}, config_.seed);
    const Cell cell = Cell::cube(cube_edge_for_packing_fraction(p, config_.phi0));
    // Positions from a stream of their own, so that the diameters do not depend on them.
    random_insertion(p, cell, config_.seed ^ 0x5eed5eed5eed5eedULL);
    auto driver = std::make_unique<ParrinelloRahman>(cell_dynamics_params(config_), cell.h());
    driver_ = driver.get();
    solid_volume_ = solid_volume(p);
    sim_ = std::make_unique<Simulation>(std::move(p), cell, config_.sim, std::move(driver));
    sim_->set_potential_energy(false); // no observable of a run uses it (model only what is read)
    record_sample();
}

ArrestRun::ArrestRun(const RunConfig& config, const RunCheckpoint& cp)
    : config_(config), detector_(config.arrest) {
    throw_if_invalid(config_.validate());
    auto driver =
        std::make_unique<ParrinelloRahman>(cell_dynamics_params(config_), cp.reference_cell);
    driver->restore(cp.reference_cell, cp.half_kicks, cp.quench_remaining);
    driver_ = driver.get();
    solid_volume_ = solid_volume(cp.simulation.particles);
    sim_ = std::make_unique<Simulation>(cp.simulation, config_.sim, std::move(driver));
    sim_->set_potential_energy(false);
    detector_.restore(cp.detector);
    progress_ = cp.progress;
    // A censored run given a later t_max continues.
    if (progress_.finished && !detector_.arrested() && !progress_.runaway &&
        sim_->time() < config_.t_max - 0.5 * config_.sim.dt)
        progress_.finished = false;
}

RunCheckpoint ArrestRun::checkpoint() const {
    RunCheckpoint cp;
    cp.simulation = sim_->state();
    cp.reference_cell = driver_->reference_cell();
    cp.half_kicks = driver_->half_kicks();
    cp.quench_remaining = driver_->quench_remaining();
    cp.detector = detector_.state();
    cp.progress = progress_;
    return cp;
}

RunSample ArrestRun::sample_now() const {
    const Simulation& s = *sim_;
    RunSample r;
    r.t = s.time();
    const Mat3& L = s.cell().velocity_gradient();
    r.gamma_dot = shear_rate_invariant(L);
    r.volumetric_rate = volumetric_rate(L);
    r.gamma_dot_full = full_strain_rate(L);
    r.phi = packing_fraction(s.particles(), s.cell());
    r.cauchy = s.stress();
    const StressInvariants inv = stress_invariants(r.cauchy);
    r.p = inv.p;
    r.tau = inv.tau;
    r.mu = inv.mu;
    r.Z = coordination_number(s.force_sums().contacts, s.particles().size());
    r.sliding_fraction = s.force_sums().contacts ? static_cast<double>(s.force_sums().sliding) /
                                                       static_cast<double>(s.force_sums().contacts)
                                                 : 0.0;
    r.ke_translational = translational_kinetic_energy(s.particles());
    r.ke_rotational = rotational_kinetic_energy(s.particles());
    r.h = s.cell().h();
    // The measured stress pulled back to the reference cell, in the PK2 sense of the control:
    // S = p_a I + J F^-1 (sigma - p_a I) F^-T.
    const Mat3 F = r.h * driver_->reference_cell().inverse();
    const Mat3 F_inv = F.inverse();
    const double p_a = driver_->applied_pressure();
    r.pk2 = p_a * Mat3::Identity() +
            F.determinant() * F_inv * (r.cauchy - p_a * Mat3::Identity()) * F_inv.transpose();
    return r;
}

void ArrestRun::record_sample() {
    progress_.samples.push_back(sample_now());
    ++progress_.sample_index;
    if (observer_)
        observer_(*this);
}

std::pair<double, double> ArrestRun::mu_window_mean(double t_end) const {
    // Under the PRL's first-crossing criterion the history holds exactly the window (the
    // arithmetic of earlier versions, kept bit for bit); under the sustained one it reaches
    // further back, and the window [t_end - mu_window, t_end] is picked out of it.
    const bool all = config_.arrest.criterion == ArrestCriterion::first_crossing;
    double sum = 0.0, first = t_end;
    long count = 0;
    for (const auto& [tt, mu] : progress_.mu_history)
        if (all || (tt >= t_end - config_.mu_window && tt <= t_end)) {
            sum += mu;
            first = std::min(first, tt);
            ++count;
        }
    if (count == 0)
        return {0.0, -1.0};
    return {sum / static_cast<double>(count), t_end - first};
}

double ArrestRun::mu_history_span() const {
    return config_.mu_window + (config_.arrest.criterion == ArrestCriterion::sustained
                                    ? config_.arrest.sustain_time
                                    : 0.0);
}

double ArrestRun::next_sample_time() const {
    if (config_.sampling == Sampling::linear)
        return static_cast<double>(progress_.sample_index) * config_.sample_interval;
    // Sample 0 is t = 0; then t = 10^((k - 1) / samples_per_decade) tau0 for k >= 1.
    return std::pow(10.0, static_cast<double>(progress_.sample_index - 1) / config_.samples_per_decade);
}

namespace {
// Ratio of the largest to the smallest singular value of h: 1 for a cube, large for a needle
// or a sheet. From the eigenvalues of h^T h (closed form for 3 x 3, no iteration).
double cell_stretch(const Mat3& h) {
    Eigen::SelfAdjointEigenSolver<Mat3> eig;
    eig.computeDirect(h.transpose() * h, Eigen::EigenvaluesOnly);
    const auto& ev = eig.eigenvalues(); // ascending
    return ev[0] > 0.0 ? std::sqrt(ev[2] / ev[0]) : std::numeric_limits<double>::infinity();
}
} // namespace

bool ArrestRun::advance(const std::function<bool()>& pause, long pause_check_steps) {
    const double start = omp_get_wtime();
    Simulation& s = *sim_;
    while (!progress_.finished) {
        s.step();
        const double t = s.time();
        const Mat3& L = s.cell().velocity_gradient();
        const double rate =
            config_.arrest.rate == ArrestRate::full ? full_strain_rate(L) : shear_rate_invariant(L);
        if (s.step_count() % config_.mu_every == 0) {
            progress_.mu_history.emplace_back(t, stress_invariants(s.stress()).mu);
            // Under the sustained criterion t_c lies sustain_time in the past when it is
            // found, so the window before it must still be at hand.
            while (!progress_.mu_history.empty() && progress_.mu_history.front().first < t - mu_history_span())
                progress_.mu_history.pop_front();
        }
        const bool was_arrested = detector_.arrested();
        const bool arrested = detector_.update(t, rate, solid_volume_ / s.cell().volume());
        if (arrested && !was_arrested) {
            const auto [mean, used] = mu_window_mean(*detector_.t_c());
            progress_.mu_at_arrest = used < 0.0 ? stress_invariants(s.stress()).mu : mean;
            progress_.mu_window_used = std::max(used, 0.0);
            record_sample(); // the state at t_c (at t_c + sustain_time when sustained)
        }
        if (t >= next_sample_time())
            record_sample();
        const bool done_arrested = arrested && t >= *detector_.t_c() + config_.hold_time;
        const bool done_censored = t >= config_.t_max - 0.5 * config_.sim.dt;
        // Checked every step (three cross products): it must stop the run before the
        // neighbour list can no longer be built.
        progress_.runaway = !arrested && (s.cell().perpendicular_widths().minCoeff() <
                                     config_.runaway_width_factor * s.listing_range() ||
                                 cell_stretch(s.cell().h()) > config_.runaway_stretch);
        if (done_arrested || done_censored || progress_.runaway) {
            if (progress_.samples.back().t != t)
                record_sample();
            progress_.finished = true;
        }
        if (pause && s.step_count() % pause_check_steps == 0 && pause())
            break;
    }
    progress_.wall_seconds += omp_get_wtime() - start;
    return progress_.finished;
}

void ArrestRun::extend(double t_max) {
    if (!(t_max > config_.t_max))
        throw ConfigError(must_be("t_max of the extension", t_max, "> the run's t_max"));
    if (progress_.runaway)
        throw ConfigError("cannot extend a run that ended as a runaway flow (its cell became "
                          "too thin or too stretched to continue)");
    config_.t_max = t_max;
    if (!detector_.arrested())
        progress_.finished = false;
}

RunResult ArrestRun::result() const {
    RunResult r;
    r.arrested = detector_.arrested();
    r.t_c = detector_.t_c().value_or(0.0);
    r.t_c_sustained = detector_.t_c_sustained().value_or(-1.0);
    r.t_c_first_crossing = detector_.t_first_crossing().value_or(-1.0);
    r.t_end = sim_->time();
    r.runaway = progress_.runaway;
    r.t_max = config_.t_max;
    r.steps = sim_->step_count();
    const RunSample now = sample_now();
    if (r.arrested) {
        r.mu = progress_.mu_at_arrest;
        r.mu_window_used = progress_.mu_window_used;
        // phi and Z at t_c: the first sample at or after it (recorded at arrest; under the
        // sustained criterion at most sustain_time later, with the rate below threshold since).
        for (const auto& smp : progress_.samples)
            if (smp.t >= r.t_c) {
                r.phi = smp.phi;
                r.Z = smp.Z;
                break;
            }
    } else {
        const auto [mean, used] = mu_window_mean(r.t_end);
        r.mu = used < 0.0 ? now.mu : mean;
        r.mu_window_used = std::max(used, 0.0);
        r.phi = now.phi;
        r.Z = now.Z;
    }
    r.wall_seconds = progress_.wall_seconds;
    return r;
}

} // namespace flowarrest::sim

#include "sim/simulation.hpp"

#include "common/errors.hpp"

#include "sim/integrator.hpp"
#include "sim/observables.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

namespace flowarrest::sim {

namespace {

// The inner list's springs at their places in the full list (zero elsewhere), and back.
void springs_to_full(const std::vector<TangentialSpring>& inner,
                     const std::vector<std::int32_t>& to_full, std::size_t full_size,
                     std::vector<TangentialSpring>& by_full) {
    by_full.assign(full_size, TangentialSpring{});
    for (std::size_t q = 0; q < to_full.size(); ++q)
        by_full[static_cast<std::size_t>(to_full[q])] = inner[q];
}
void springs_from_full(const std::vector<TangentialSpring>& by_full,
                       const std::vector<std::int32_t>& to_full,
                       std::vector<TangentialSpring>& inner) {
    inner.resize(to_full.size());
    for (std::size_t q = 0; q < to_full.size(); ++q)
        inner[q] = by_full[static_cast<std::size_t>(to_full[q])];
}

} // namespace

std::vector<std::string> SimulationParams::validate() const {
    auto problems = contact.validate();
    if (!(std::isfinite(dt) && dt > 0.0))
        problems.push_back(must_be("dt", dt, "> 0"));
    if (!(std::isfinite(skin) && skin > 0.0))
        problems.push_back(must_be("skin", skin, "> 0"));
    if (!(std::isfinite(inner_skin) && inner_skin >= 0.0))
        problems.push_back(must_be("inner_skin", inner_skin, ">= 0"));
    if (!(std::isfinite(drag) && drag >= 0.0))
        problems.push_back(must_be("drag", drag, ">= 0"));
    if (!(max_overlap_ratio > 0.0 && max_overlap_ratio < 1.0))
        problems.push_back(must_be("max_overlap_ratio", max_overlap_ratio, "in (0, 1)"));
    if (sort_interval < 0)
        problems.push_back(must_be("sort_interval", static_cast<double>(sort_interval), ">= 0"));
    if (finite_check_interval < 1)
        problems.push_back(
            must_be("finite_check_interval", static_cast<double>(finite_check_interval), ">= 1"));
    return problems;
}

Simulation::Simulation(Particles particles, const Cell& cell, const SimulationParams& params,
                       std::unique_ptr<CellDriver> driver)
    : particles_(std::move(particles)), cell_(cell), params_(params), driver_(std::move(driver)),
      neighbors_(params.skin, params.inner_skin) {
    throw_if_invalid(params_.validate());
    if (particles_.size() == 0)
        throw ConfigError("number of particles N must be > 0 (got 0)");
    if (!driver_)
        throw ConfigError("a cell driver is required");
    ids_.resize(particles_.size());
    for (std::size_t i = 0; i < ids_.size(); ++i)
        ids_[i] = static_cast<std::int32_t>(i);
    rebuild();
}

Simulation::Simulation(const SimulationState& st, const SimulationParams& params,
                       std::unique_ptr<CellDriver> driver)
    : particles_(st.particles), ids_(st.ids), last_sort_step_(st.last_sort_step), cell_(st.h, st.L),
      params_(params), driver_(std::move(driver)), neighbors_(params.skin, params.inner_skin),
      springs_(st.springs),
      sums_(st.sums), step_(st.step), rebuilds_(st.rebuilds), reductions_(st.reductions) {
    throw_if_invalid(params_.validate());
    if (!driver_)
        throw ConfigError("a cell driver is required");
    if (particles_.size() == 0 || ids_.size() != particles_.size())
        throw ConfigError("saved state: particle arrays and ids differ in length");
    neighbors_.restore(st.neighbors);
    // The saved springs are parallel to the full list (state()).
    if (params_.contact.frictional() && springs_.size() != neighbors_.pairs().size())
        throw ConfigError("saved state: springs and pairs differ in number");
    if (neighbors_.two_level()) {
        // Filtered now rather than when the saved run last did: the forces do not depend on it.
        springs_by_full_.swap(springs_);
        neighbors_.filter_inner(particles_.s, particles_.radius, cell_);
        if (params_.contact.frictional())
            springs_from_full(springs_by_full_, neighbors_.inner_to_full(), springs_);
    }
}

SimulationState Simulation::state() const {
    // Springs parallel to the full list, so that a state does not depend on the inner one.
    std::vector<TangentialSpring> springs = springs_;
    if (neighbors_.two_level() && !springs_.empty())
        springs_to_full(springs_, neighbors_.inner_to_full(), neighbors_.pairs().size(), springs);
    return {particles_,         ids_,    last_sort_step_, cell_.h(), cell_.velocity_gradient(),
            neighbors_.state(), springs, sums_,           step_,     rebuilds_,
            reductions_};
}

void Simulation::set_driver(std::unique_ptr<CellDriver> driver) {
    if (!driver)
        throw ConfigError("a cell driver is required");
    driver_ = std::move(driver);
}

void Simulation::set_contact_params(const ContactParams& contact) {
    throw_if_invalid(contact.validate());
    params_.contact = contact;
    if (!contact.frictional())
        springs_.clear(); // a frictionless model keeps no history
    else if (springs_.size() != neighbors_.force_pairs().size())
        springs_.assign(neighbors_.force_pairs().size(), TangentialSpring{});
}

void Simulation::set_drag(double drag) {
    if (!(std::isfinite(drag) && drag >= 0.0))
        throw ConfigError(must_be("drag", drag, ">= 0"));
    params_.drag = drag;
}

void Simulation::rebuild(bool force_reduction) {
    rebuild_list(force_reduction);
    recompute_forces();
}

void Simulation::rebuild_list(bool force_reduction) {
    if (force_reduction || cell_.needs_reduction()) {
        const Mat3i M = cell_.reduce();
        driver_->on_lattice_reduction(M);
        const Mat3 M_inv = M.cast<double>().inverse(); // exact: M is unit upper-triangular integer
        for (auto& s : particles_.s)
            s = M_inv * s;
        ++reductions_;
    }
    for (auto& s : particles_.s) {
        for (int k = 0; k < 3; ++k) {
            s[k] -= std::floor(s[k]);
            if (s[k] >= 1.0)
                s[k] = 0.0; // floor of a tiny negative number rounds up to 1
        }
    }
    std::vector<std::int32_t> new_to_old;
    if (params_.sort_interval > 0 &&
        (last_sort_step_ < 0 || step_ - last_sort_step_ >= params_.sort_interval)) {
        // Neighbours close in memory: fewer cache misses in the force loop, and threads
        // that share few cache lines.
        const double max_radius =
            *std::max_element(particles_.radius.begin(), particles_.radius.end());
        new_to_old = spatial_order(particles_.s, cell_, 2.0 * max_radius + params_.skin);
        particles_.permute(new_to_old);
        std::vector<std::int32_t> ids(ids_.size());
        for (std::size_t k = 0; k < ids.size(); ++k)
            ids[k] = ids_[static_cast<std::size_t>(new_to_old[k])];
        ids_.swap(ids);
        last_sort_step_ = step_;
    }
    update_real_positions(particles_, cell_);
    // The old list is only needed to carry the springs: a frictionless run does not copy it.
    const bool carry = params_.contact.frictional();
    // Every contact, so every nonzero spring, is in the force loop's list.
    const PairList old_pairs = carry ? neighbors_.force_pairs() : PairList{};
    neighbors_.build(particles_.s, particles_.radius, cell_);
    if (carry)
        springs_ = carry_springs(old_pairs, springs_, neighbors_.force_pairs(), new_to_old);
    ++rebuilds_;
}

void Simulation::refilter_inner_list() {
    // The springs go through the full list's indices: the pairs that stay keep theirs, new
    // ones start at zero (they did not touch: the old inner list held every contact).
    const bool carry = params_.contact.frictional();
    if (carry)
        springs_to_full(springs_, neighbors_.inner_to_full(), neighbors_.pairs().size(),
                        springs_by_full_);
    neighbors_.filter_inner(particles_.s, particles_.radius, cell_);
    if (carry)
        springs_from_full(springs_by_full_, neighbors_.inner_to_full(), springs_);
    ++inner_filters_;
}

void Simulation::recompute_forces() {
    stress_valid_ = false;
    sums_ = compute_forces(params_.contact, cell_, neighbors_.force_pairs(), springs_, params_.dt,
                           params_.drag, particles_, scratch_);
    check_overlap();
}

Mat3 Simulation::stress() const {
    return stress_valid_ ? stress_cache_ : cauchy_stress(particles_, cell_, sums_.virial);
}

void Simulation::step() {
    const double dt = params_.dt;
    const bool rotate = params_.contact.frictional();
    const Mat3 zero = Mat3::Zero();

    const double t0 = omp_get_wtime();
    const bool needs_stress = driver_->needs_stress();
    if (needs_stress && !stress_valid_) {
        stress_cache_ = stress();
        stress_valid_ = true;
    }
    driver_->half_kick(cell_, needs_stress ? stress_cache_ : zero, dt);
    // Half kick, drift and the list's displacement test in one pass (docs/performance.md,
    // "Fused passes"); kick_particles then drift to 1e-14, the same rebuild decision as
    // needs_rebuild (tests/sim/integrator_test.cpp).
    const DriftPlan plan = plan_drift(cell_, dt, step_ + 1);
    const NeighborList::DisplacementTest test =
        neighbors_.displacement_test(particles_.size(), plan.h_new);
    const NeighborList::DisplacementTest inner_test =
        neighbors_.inner_displacement_test(particles_.size(), plan.h_new);
    const ListChecks moved =
        kick_and_drift(particles_, cell_, plan, dt, rotate, test, inner_test);
    ++step_;
    const double t1 = omp_get_wtime();

    // The full list is rebuilt on exactly the steps it would be without the inner one.
    const bool must_rebuild = cell_.needs_reduction() || test.rebuild_now || moved.full;
    double t2 = omp_get_wtime();
    if (must_rebuild) {
        rebuild_list();
        t2 = omp_get_wtime();
    } else if (neighbors_.two_level() && (inner_test.rebuild_now || moved.inner)) {
        refilter_inner_list();
        t2 = omp_get_wtime();
    }
    recompute_forces();
    const double t3 = omp_get_wtime();
    // The second half kick, with the kinetic part of the stress summed in the same pass.
    const Mat3 kinetic = kick_particles_and_kinetic_sum(particles_, cell_.velocity_gradient(),
                                                        dt, rotate, needs_stress);
    stress_valid_ = false; // u and the virial are new
    if (needs_stress) {
        stress_cache_ = cauchy_stress_from_sums(kinetic, sums_.virial, cell_);
        stress_valid_ = true;
    }
    driver_->half_kick(cell_, needs_stress ? stress_cache_ : zero, dt);
    const double t4 = omp_get_wtime();
    timings_.integration += (t1 - t0) + (t4 - t3);
    timings_.neighbors += t2 - t1;
    timings_.forces += t3 - t2;

    if (!sums_.virial.allFinite() || step_ % params_.finite_check_interval == 0)
        check_finite();
}

void Simulation::check_overlap() const {
    if (sums_.max_overlap_ratio > params_.max_overlap_ratio) {
        std::ostringstream os;
        os << "step " << step_ << ": overlap delta/(R_i+R_j) = " << sums_.max_overlap_ratio
           << " between particles " << ids_[static_cast<std::size_t>(sums_.max_overlap_i)]
           << " and " << ids_[static_cast<std::size_t>(sums_.max_overlap_j)]
           << " exceeds max_overlap_ratio = " << params_.max_overlap_ratio
           << " (blown-up run: reduce dt or the loading rate)";
        throw NumericalError(os.str());
    }
}

void Simulation::check_finite() const {
    const auto& p = particles_;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const char* what = nullptr;
        if (!p.x[i].allFinite())
            what = "position";
        else if (!p.u[i].allFinite())
            what = "velocity";
        else if (!p.force[i].allFinite())
            what = "force";
        else if (!p.omega[i].allFinite())
            what = "angular velocity";
        else if (!p.torque[i].allFinite())
            what = "torque";
        if (what)
            throw NumericalError("step " + std::to_string(step_) + ": particle " +
                                 std::to_string(ids_[i]) + " has a non-finite " + what +
                                 " (blown-up run)");
    }
    if (!sums_.virial.allFinite())
        throw NumericalError("step " + std::to_string(step_) + ": contact virial is non-finite");
    if (!cell_.h().allFinite() || !cell_.velocity_gradient().allFinite())
        throw NumericalError("step " + std::to_string(step_) + ": cell h or L is non-finite");
}

} // namespace flowarrest::sim

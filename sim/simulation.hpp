#pragma once
// simulation: owns one run's state (particles, cell, pair list, contact history) and advances
// it step by step with a cell driver. Checks for blown-up states as it goes.
#include "sim/cell.hpp"
#include "sim/cell_driver.hpp"
#include "sim/contact_model.hpp"
#include "sim/forces.hpp"
#include "sim/neighbor_list.hpp"
#include "sim/particles.hpp"

#include <memory>
#include <string>
#include <vector>

namespace flowarrest::sim {

struct SimulationParams {
    ContactParams contact;
    double dt = 0.02;               // time step, tau0 = sqrt(m/k_n); PRL value
    double skin = 0.2;              // neighbor skin, d: a pair is listed when r < R_i + R_j + skin
    double inner_skin = 0.02;       // below skin: the force loop walks the listed pairs within
                                    // R_i + R_j + inner_skin, refiltered as they move
                                    // (NeighborList; the same bits, less work per step;
                                    // docs/performance.md). 0 or >= skin: one list
    double drag = 0.0;              // viscous drag F = -drag u, m/tau0; 0 = none
    double max_overlap_ratio = 0.2; // delta / (R_i + R_j) above which the run has blown up
    long finite_check_interval = 100; // steps between full scans for non-finite values, >= 1
    long sort_interval = 1000;        // steps between spatial re-orderings of the particle
                                      // arrays (done at a list rebuild, as LAMMPS atom_modify
                                      // sort 1000); 0 = keep the input order
    std::vector<std::string> validate() const;
};

// Wall-clock seconds spent in each part of step(), accumulated since construction.
struct StepTimings {
    double forces = 0;      // contact forces, torques and virial
    double neighbors = 0;   // rebuild checks, lattice reductions and list builds
    double integration = 0; // kicks, drift and cell driver
};

// The complete state of a simulation, enough to continue bit for bit (checkpoints).
struct SimulationState {
    Particles particles;
    std::vector<std::int32_t> ids;
    long last_sort_step = -1;
    Mat3 h = Mat3::Identity(), L = Mat3::Zero();
    NeighborState neighbors;
    std::vector<TangentialSpring> springs;
    ForceSums sums;
    long step = 0, rebuilds = 0, reductions = 0;
};

class Simulation {
  public:
    // particles: with scaled positions s set (other positions are derived). Throws ConfigError
    // for invalid parameters or a cell narrower than twice the listing range.
    Simulation(Particles particles, const Cell& cell, const SimulationParams& params,
               std::unique_ptr<CellDriver> driver);

    // Continues from a saved state, exactly (no rebuild, no force evaluation).
    Simulation(const SimulationState& state, const SimulationParams& params,
               std::unique_ptr<CellDriver> driver);
    SimulationState state() const;

    // One velocity-Verlet step. Throws NumericalError (with step and particle) on blow-up.
    void step();
    void run(long steps) {
        for (long k = 0; k < steps; ++k)
            step();
    }

    void set_driver(std::unique_ptr<CellDriver> driver);
    void set_contact_params(const ContactParams& contact);
    void set_drag(double drag);
    // Which force kernel runs (both give the same bits; for tests and benchmarks).
    void set_force_kernel(ForceKernel kernel) { scratch_.kernel = kernel; }
    // Sum the contacts' elastic energy into force_sums().potential_energy every step (the
    // default; off, it stays 0 and the force loop is 2.7% cheaper at N = 1e4).
    void set_potential_energy(bool on) { scratch_.potential_energy = on; }
    // Move the force loop's split between threads toward equal busy times (the default), or
    // split by listed pairs only. The same bits either way; for benchmarks.
    void set_balance_by_time(bool on) {
        scratch_.balance_by_time = on;
        if (!on)
            scratch_.split_bounds.clear(); // equal shares (the flags follow the split)
    }

    // Rebuilds the pair list now, after a lattice reduction when requested (and always when
    // the cell needs one), then recomputes forces with the current velocities.
    void rebuild(bool force_reduction = false);
    // Recomputes forces, torques and the virial at the current state; advances the springs
    // by one dt as a step would. For tests and for drivers that need a fresh stress.
    void recompute_forces();

    // Particles in the simulation's internal (spatially sorted) order; ids()[k] is the index
    // that particle k had in the Particles given to the constructor.
    const Particles& particles() const { return particles_; }
    const std::vector<std::int32_t>& ids() const { return ids_; }
    Particles& mutable_particles() {
        stress_valid_ = false;
        return particles_;
    }
    const Cell& cell() const { return cell_; }
    const SimulationParams& params() const { return params_; }
    // The pairs the force loop walks (the inner list when params().inner_skin > 0); springs()
    // is parallel to it.
    const PairList& pairs() const { return neighbors_.force_pairs(); }
    // Every listed pair (within R_i + R_j + skin at the last build).
    const PairList& listed_pairs() const { return neighbors_.pairs(); }
    // Largest pair distance the neighbour list holds (max diameter + skin); 0 before a build.
    double listing_range() const { return neighbors_.listing_range(); }
    const std::vector<TangentialSpring>& springs() const { return springs_; }
    const ForceSums& force_sums() const { return sums_; }
    const CellDriver& driver() const { return *driver_; }

    // Symmetrised Cauchy stress of the current state.
    Mat3 stress() const;

    long step_count() const { return step_; }
    double time() const { return static_cast<double>(step_) * params_.dt; }
    long neighbor_rebuilds() const { return rebuilds_; }
    long lattice_reductions() const { return reductions_; }
    // Refilterings of the inner list between rebuilds (0 without one).
    long inner_filters() const { return inner_filters_; }
    const StepTimings& timings() const { return timings_; }

  private:
    void rebuild_list(bool force_reduction = false);
    void refilter_inner_list();
    void check_overlap() const;
    void check_finite() const;

    Particles particles_;
    std::vector<std::int32_t> ids_;
    long last_sort_step_ = -1;
    Cell cell_;
    SimulationParams params_;
    std::unique_ptr<CellDriver> driver_;
    NeighborList neighbors_;
    std::vector<TangentialSpring> springs_; // parallel to pairs(); empty when frictionless
    std::vector<TangentialSpring> springs_by_full_; // scratch: springs_ moved to the full list
    ForceScratch scratch_;
    ForceSums sums_;
    long step_ = 0;
    long rebuilds_ = 0;
    long reductions_ = 0;
    long inner_filters_ = 0;
    StepTimings timings_;
    // The stress after a step's second kick is the one the next step's first kick needs
    // (same u, same virial): computed once, used twice.
    Mat3 stress_cache_ = Mat3::Zero();
    bool stress_valid_ = false;
};

} // namespace flowarrest::sim

#pragma once
// The standard benchmark scene of issue 2, built the way ../shared/lammps-bench/in.prep builds it
// for LAMMPS: random insertion at phi 0.10, frictionless affine compression to phi 0.600 over
// 10000 steps, 2000 steps with viscous drag 0.05; then friction mu_s and simple shear in xy at
// erate (fix deform xy erate remap v there, SLLOD here). Shared by bench_core (throughput) and
// shear_rheology (the stresses of the same scene against LAMMPS').
#include "sim/cell_driver.hpp"
#include "sim/observables.hpp"
#include "sim/preparation.hpp"
#include "sim/simulation.hpp"

#include <cmath>
#include <memory>
#include <optional>

namespace flowarrest::bench {

// The contact parameters of the LAMMPS decks: pair gran/hooke/history 1.0 2/7 0.5 NULL mu 1.
inline sim::SimulationParams standard_scene_params() {
    sim::SimulationParams params;
    params.contact.k_n = 1.0;
    params.contact.k_t = 2.0 / 7.0;
    params.contact.gamma_n = 0.5;
    params.contact.gamma_t = 0.25;
    params.contact.mu_s = 0.0; // frictionless preparation
    params.dt = 0.02;
    params.skin = 0.2;
    return params;
}

// The dense packing, with friction mu_s switched on and the shear driver set (not yet run).
inline std::unique_ptr<sim::Simulation> prepare_standard_scene(long n, double mu_s,
                                                               unsigned long seed,
                                                               sim::ForceKernel kernel,
                                                               double erate = 1e-3,
                                                               std::optional<double> inner_skin = {}) {
    using namespace flowarrest::sim;
    Particles particles = make_polydisperse({n, 0.1, 1.0}, seed);
    const double phi_insert = 0.10, phi_dense = 0.600;
    const Cell cell = Cell::cube(cube_edge_for_packing_fraction(particles, phi_insert));
    random_insertion(particles, cell, seed + 1);

    SimulationParams params = standard_scene_params();
    if (inner_skin) // else the library's default
        params.inner_skin = *inner_skin;
    // Affine compression phi 0.10 -> 0.600 in 10000 steps: ln(V0/V1) = 3 rate T.
    const long compress_steps = 10000;
    const double rate = std::log(phi_dense / phi_insert) / (3.0 * compress_steps * params.dt);
    auto sim = std::make_unique<Simulation>(
        std::move(particles), cell, params,
        std::make_unique<PrescribedDeformation>(PrescribedDeformation::isotropic(-rate)));
    sim->set_force_kernel(kernel);
    sim->set_potential_energy(false); // as a run (and LAMMPS between thermo steps)
    sim->run(compress_steps);
    sim->set_driver(std::make_unique<PrescribedDeformation>(PrescribedDeformation::none()));
    sim->set_drag(0.05);
    sim->run(2000);
    sim->set_drag(0.0);

    ContactParams sheared = params.contact;
    sheared.mu_s = mu_s;
    sim->set_contact_params(sheared);
    sim->set_driver(
        std::make_unique<PrescribedDeformation>(PrescribedDeformation::simple_shear_xy(erate)));
    return sim;
}

// What a steady-shear run samples, as LAMMPS' compute pressure NULL virial does: the contact
// (virial) stress only, compressive-positive, so a positive shear rate has shear = -sigma_xy.
struct ContactStressSample {
    double p = 0, shear = 0, z = 0; // pressure, shear stress, contacts per particle
};

inline ContactStressSample sample_contact_stress(const sim::Simulation& sim) {
    const sim::Mat3& w = sim.force_sums().virial;
    const double volume = sim.cell().volume();
    return {w.trace() / (3.0 * volume), -0.5 * (w(0, 1) + w(1, 0)) / volume,
            sim::coordination_number(sim.force_sums().contacts, sim.particles().size())};
}

} // namespace flowarrest::bench

#pragma once
// Small reproducible scenes shared by the tests.
#include "sim/arrest_run.hpp"
#include "sim/cell.hpp"
#include "sim/particles.hpp"
#include "sim/simulation.hpp"

#include <cstdint>
#include <memory>

namespace flowarrest::testing {

// n polydisperse spheres (width 0.1) inserted at packing fraction phi in a cube, with random
// peculiar velocities of rms speed v_rms per component and, if spin > 0, random spins.
struct GasScene {
    sim::Particles particles;
    sim::Cell cell;
};
GasScene make_gas(long n, double phi, std::uint64_t seed, double v_rms, double spin = 0.0);

// A frictionless dense packing: inserted at phi 0.3, compressed affinely to phi_final over
// compress_steps, then relaxed with drag. Returns the simulation, driver at rest.
std::unique_ptr<sim::Simulation> make_dense(long n, double phi_final, std::uint64_t seed,
                                            const sim::SimulationParams& params,
                                            long compress_steps = 4000);

// Monodisperse FCC crystal, 4 k^3 spheres, nearest neighbours at `spacing` < D = 1, so that
// all 12 contacts of every sphere are compressed; small deterministic velocities of size v.
GasScene compressed_fcc(int k, double spacing, double v);

// The cell every run used before the control modes: PK2 control against the dilute initial
// cube, one cell mass W = N m l^2 for all six components, no quench, the PRL's arrest test
// (deviatoric rate, first crossing) (for the tests of that
// behaviour: runaway flows, the PK2 mapping of tau_a to mu).
inline void use_legacy_pk2_cell(sim::RunConfig& c) {
    c.control = sim::ControlMode::pk2;
    c.reference = sim::ReferencePolicy::fixed;
    c.cell_mass_factor = 1.0;
    c.volume_mass_factor = 1.0;
    c.volume_quench = sim::VolumeQuench::off;
    c.volume_damping = 0.0;
    c.arrest.rate = sim::ArrestRate::deviatoric;
    c.arrest.criterion = sim::ArrestCriterion::first_crossing;
}

} // namespace flowarrest::testing

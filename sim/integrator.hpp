#pragma once
// integrator: velocity Verlet for translation and rotation of the particles and for the cell
// shape, split in half steps around the force evaluation (docs/method.md section 4.5).
//
// Equations of motion (SLLOD-type coupling, LAMMPS fix nh):
//   dr/dt = u + L r,   m du/dt = F - m L u,   I domega/dt = T,   dh/dt = L h.
// Under steady simple shear (L^2 = 0) this is Newton's law in the lab frame.
#include "sim/cell.hpp"
#include "sim/neighbor_list.hpp"
#include "sim/particles.hpp"

namespace flowarrest::sim {

// u <- exp(-L dt/4) u; u += (dt/2) F/m; u <- exp(-L dt/4) u; and omega += (dt/2) T/I when
// rotate is set (a frictionless model has no torques and skips it).
void kick_particles(Particles& p, const Mat3& L, double dt, bool rotate);

// h <- exp(L dt) h; s += dt h_mid^-1 u with h_mid = exp(L dt/2) h; x <- h s.
// Throws NumericalError naming the step when h becomes non-finite or inverted. The step uses
// kick_and_drift; this unfused form (Eigen's products) is its reference in the tests.
void drift(Particles& p, Cell& cell, double dt, long step);

// kick_particles then drift, in one pass over the particles (the same operations per
// particle as drift's Eigen products, in another order: equal to 1e-14, tests/sim/
// integrator_test.cpp), with the neighbour list's displacement test of the moved particles
// folded in (the same decision as NeighborList::needs_rebuild). plan: plan_drift of this cell (h after the drift, h_mid^-1); test:
// NeighborList::displacement_test for plan.h_new. Returns whether some particle moved past
// the list's limit (always false when test.rebuild_now, which the caller handles).
struct DriftPlan {
    bool moves_cell = false; // L != 0: h changes to h_new
    Mat3 h_new, h_mid_inv;
};
DriftPlan plan_drift(const Cell& cell, double dt, long step);
bool kick_and_drift(Particles& p, Cell& cell, const DriftPlan& plan, double dt, bool rotate,
                    const NeighborList::DisplacementTest& test);
// The same with the inner list's test folded in too (NeighborList::inner_displacement_test
// for plan.h_new; checked only when the full list's test is): which limits were passed.
struct ListChecks {
    bool full = false;  // some particle moved past the full list's limit
    bool inner = false; // ... past the inner list's limit
};
ListChecks kick_and_drift(Particles& p, Cell& cell, const DriftPlan& plan, double dt,
                          bool rotate, const NeighborList::DisplacementTest& test,
                          const NeighborList::DisplacementTest& inner_test);

// The second half kick with the kinetic stress sum m u u^T of the kicked velocities
// accumulated in the same pass when the loop runs on one thread (the sum in particle order
// either way: kick_particles then kinetic_stress_sum up to the evaluation order of m u u^T,
// and the same bits for any thread count). want_sum false: kick only, returns zero.
Mat3 kick_particles_and_kinetic_sum(Particles& p, const Mat3& L, double dt, bool rotate,
                                    bool want_sum);

// x <- h s for every particle.
void update_real_positions(Particles& p, const Cell& cell);

} // namespace flowarrest::sim

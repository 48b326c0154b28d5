#pragma once
// integrator: velocity Verlet for translation and rotation of the particles and for the cell
// shape, split in half steps around the force evaluation (docs/method.md section 4.5).
//
// Equations of motion (SLLOD-type coupling, LAMMPS fix nh):
//   dr/dt = u + L r,   m du/dt = F - m L u,   I domega/dt = T,   dh/dt = L h.
// Under steady simple shear (L^2 = 0) this is Newton's law in the lab frame.
#include "sim/cell.hpp"
#include "sim/particles.hpp"

namespace flowarrest::sim {

// u <- exp(-L dt/4) u; u += (dt/2) F/m; u <- exp(-L dt/4) u; and omega += (dt/2) T/I when
// rotate is set (a frictionless model has no torques and skips it).
void kick_particles(Particles& p, const Mat3& L, double dt, bool rotate);

// h <- exp(L dt) h; s += dt h_mid^-1 u with h_mid = exp(L dt/2) h; x <- h s.
// Throws NumericalError naming the step when h becomes non-finite or inverted.
void drift(Particles& p, Cell& cell, double dt, long step);

// x <- h s for every particle.
void update_real_positions(Particles& p, const Cell& cell);

} // namespace flowarrest::sim

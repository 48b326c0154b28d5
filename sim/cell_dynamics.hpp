#pragma once
// cell_dynamics: the stress-controlled Parrinello-Rahman cell (METHOD.md section 4.3, Form B,
// the strain-rate form of LAMMPS fix nph tri without MTK or chain terms):
//
//   W dL_ab/dt = V (sigma_ab - p_a delta_ab) - (h Sigma h^T)_ab,   a <= b; L_ab = 0 for a > b
//   Sigma = V0 h0^-1 (S - p_a I) h0^-T
//
// S is the applied second Piola-Kirchhoff stress (p_a on the diagonal on average, tau_a in xy),
// sigma the measured Cauchy stress (compressive-positive), h0 the reference cell. At balance
// sigma - p_a I = J^-1 F (S - p_a I) F^T with F = h h0^-1: the pressure is controlled exactly,
// the deviator in the PK2 sense (the PRL's footnote).
#include "sim/cell_driver.hpp"

#include <string>
#include <vector>

namespace flowarrest::sim {

// Which cell the PK2 term refers to (METHOD.md section 5).
enum class ReferencePolicy {
    flip_consistent, // P1: h0 <- h0 M at every lattice reduction (F, Sigma invariant)
    fixed,           // P2: h0 = the initial cell for the whole run (LAMMPS fix nh default)
    reset_every,     // P3: h0 <- h every reset_interval steps (LAMMPS nreset)
    current,         // P4: h0 = h always: pure Cauchy control, W dL = V (sigma - S)
};
const char* to_string(ReferencePolicy p);

struct CellDynamicsParams {
    Mat3 applied_stress = Mat3::Zero(); // S, compressive-positive, symmetric
    double mass_w = 1.0;                // cell mass W (mass x length^2), > 0
    double damping = 0.0; // cell drag rate, 1/time, >= 0: L *= exp(-damping dt/2) per half kick
    ReferencePolicy reference = ReferencePolicy::fixed;
    long reset_interval = 1000; // steps, for reset_every
    std::vector<std::string> validate() const;

    // The PRL's tensor: S = p_a I + tau_a (e_x e_y^T + e_y e_x^T).
    static Mat3 paper_stress(double p_a, double tau_a);
};

class ParrinelloRahman final : public CellDriver {
  public:
    // reference_cell: h0 (normally the initial cell).
    ParrinelloRahman(const CellDynamicsParams& params, const Mat3& reference_cell);

    void half_kick(Cell& cell, const Mat3& stress, double dt) override;
    bool needs_stress() const override { return true; }
    void on_lattice_reduction(const Mat3i& M) override;
    std::string name() const override { return "parrinello_rahman"; }

    // The force on the cell, V (sigma - p_a I) - h Sigma h^T, upper triangle (lower zeroed).
    Mat3 driving_force(const Cell& cell, const Mat3& stress) const;
    // Strain energy (1/2) tr(Sigma h^T h) + p_a V: with the kinetic energies and U, the
    // conserved quantity of an elastic system (METHOD.md 4.3).
    double cell_potential_energy(const Cell& cell) const;
    double cell_kinetic_energy(const Cell& cell) const;
    const Mat3& reference_cell() const { return h0_; }
    const CellDynamicsParams& params() const { return params_; }
    double applied_pressure() const { return p_a_; }
    long half_kicks() const { return half_kicks_; }
    // Continues from a checkpoint: the reference cell in use and the half kicks done.
    void restore(const Mat3& reference_cell, long half_kicks) {
        set_reference(reference_cell);
        half_kicks_ = half_kicks;
    }

  private:
    void set_reference(const Mat3& h0);

    CellDynamicsParams params_;
    double p_a_;
    Mat3 h0_;
    Mat3 sigma_pk2_; // Sigma = V0 h0^-1 (S - p_a I) h0^-T
    long half_kicks_ = 0;
};

} // namespace flowarrest::sim

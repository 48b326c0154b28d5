#pragma once
// cell_dynamics: the stress-controlled cell. In the default PK2 mode it is the
// Parrinello-Rahman cell of docs/method.md section 4.3, Form B (the strain-rate form of LAMMPS fix
// nph tri without MTK or chain terms):
//
//   W dL_ab/dt = V (sigma_ab - p_a delta_ab) - (h Sigma h^T)_ab,   a <= b; L_ab = 0 for a > b
//   Sigma = V0 h0^-1 (S - p_a I) h0^-T
//
// S is the applied stress (p_a on the diagonal on average, tau_a in xy), sigma the measured
// Cauchy stress (compressive-positive), h0 the reference cell. At balance
// sigma - p_a I = J^-1 F (S - p_a I) F^T with F = h h0^-1 (the PRL's footnote). The Cauchy and
// mixed modes replace the force by V (sigma - S), the mixed one projected onto the volume and
// the xy tilt (docs/simulate.md, "Stress-control modes").
#include "sim/cell_driver.hpp"

#include <optional>
#include <string>
#include <vector>

namespace flowarrest::sim {

// Which cell the PK2 term refers to (docs/method.md section 5).
enum class ReferencePolicy {
    flip_consistent, // P1: h0 <- h0 M at every lattice reduction (F, Sigma invariant)
    fixed,           // P2: h0 = the initial cell for the whole run (LAMMPS fix nh default)
    reset_every,     // P3: h0 <- h every reset_interval steps (LAMMPS nreset)
    current,         // P4: h0 = h always: pure Cauchy control, W dL = V (sigma - S)
};
const char* to_string(ReferencePolicy p);

// What the cell's degrees of freedom respond to (docs/simulate.md, "Stress-control modes").
// The target is always S; the modes differ in which components of L move and in which sense
// (PK2 or Cauchy) the deviator is held. Values are stored in run files by name.
enum class ControlMode {
    pk2,    // all six components, Form B; deviator in the PK2 sense of the reference cell
    cauchy, // all six components, W dL = V (sigma - S): Cauchy control (= pk2 with current)
    mixed,  // stress-controlled simple shear: the volume (L = e I / 3) responds to p - p_a and
            // the xy tilt to sigma_xy - tau_a; the other four components of L stay zero
};
const char* to_string(ControlMode m);

// When the volume mode is quenched (FIRE's power test, see CellDynamicsParams).
enum class VolumeQuench {
    off,
    first,  // the first volume_quench_count overshoots only (the collapse hitting the jammed
            // packing and the bounce back), then the plain cell
    always, // every half kick (in flow it fires at every pressure fluctuation)
};
const char* to_string(VolumeQuench q);
std::optional<VolumeQuench> volume_quench_from_string(const std::string& s);
// The mode named s, or nullopt.
std::optional<ControlMode> control_mode_from_string(const std::string& s);

struct CellDynamicsParams {
    Mat3 applied_stress = Mat3::Zero(); // S, compressive-positive, symmetric
    double mass_w = 1.0;                // cell mass W (mass x length^2), > 0
    double damping = 0.0; // cell drag rate, 1/time, >= 0: L *= exp(-damping dt/2) per half kick
    ReferencePolicy reference = ReferencePolicy::fixed; // pk2 mode only
    long reset_interval = 1000;                         // steps, for reset_every
    ControlMode control = ControlMode::pk2;
    // The isotropic part of L, (tr L / 3) I, has its own mass, drag and quench: in steady flow
    // the volume rate averages to zero, so what acts on it alone leaves the flowing stress
    // unbiased, while it governs the collapse from the dilute start and its rebound.
    double volume_mass_w = 0.0;  // mass of the isotropic mode; <= 0 would mean "= mass_w"
    double volume_damping = 0.0; // 1/time, >= 0: e *= exp(-volume_damping dt/2) per half kick
                                 // (under VolumeQuench::first only once the quench has fired)
    // FIRE's power test on the volume: when the isotropic force and rate have opposite signs
    // (the cell moves against its driving force: it has overshot) the volume rate is zeroed.
    VolumeQuench volume_quench = VolumeQuench::off;
    long volume_quench_count = 2; // overshoots quenched under VolumeQuench::first, >= 1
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
    // conserved quantity of an elastic system (docs/method.md section 4.3).
    double cell_potential_energy(const Cell& cell) const;
    double cell_kinetic_energy(const Cell& cell) const;
    // The mass the isotropic mode uses (volume_mass_w, or mass_w when that is <= 0).
    double volume_mass() const;
    const Mat3& reference_cell() const { return h0_; }
    const CellDynamicsParams& params() const { return params_; }
    double applied_pressure() const { return p_a_; }
    long half_kicks() const { return half_kicks_; }
    // Sum of the momentum the volume quench removed, W_v x (change of tr L / 3), since this
    // object was made (a diagnostic, not checkpointed). Over a span T it biases the mean
    // pressure by -quench_impulse / (mean V x T): bench/quench_bias measures that.
    double quench_impulse() const { return quench_impulse_; }
    // The same for the volume drag: W_v x (the change of e the drag made), summed.
    double damping_impulse() const { return damping_impulse_; }
    // Whether the quench can still fire (VolumeQuench::first: until it has fired
    // volume_quench_count times), and how many times it still may under first.
    bool quench_armed() const { return quench_remaining_ > 0; }
    long quench_remaining() const { return quench_remaining_; }
    // Continues from a checkpoint: the reference cell in use, the half kicks done, the quench.
    void restore(const Mat3& reference_cell, long half_kicks, long quench_remaining) {
        set_reference(reference_cell);
        half_kicks_ = half_kicks;
        quench_remaining_ = params_.volume_quench == VolumeQuench::off ? 0 : quench_remaining;
    }

  private:
    void set_reference(const Mat3& h0);

    CellDynamicsParams params_;
    double p_a_;
    Mat3 h0_;
    Mat3 sigma_pk2_; // Sigma = V0 h0^-1 (S - p_a I) h0^-T
    long half_kicks_ = 0;
    bool volume_mode_separate_ = false;
    long quench_remaining_ = 0;
    double quench_impulse_ = 0.0;
    double damping_impulse_ = 0.0;
};

} // namespace flowarrest::sim

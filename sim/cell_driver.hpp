#pragma once
// cell_driver: what moves the cell. The integrator asks the driver for the velocity gradient L
// in two half kicks per step (before the drift and after the forces), handing it the measured
// Cauchy stress when the driver asks for it. The prescribed-deformation driver lives here; the
// stress-controlled Parrinello-Rahman driver plugs in the same way.
#include "sim/cell.hpp"

#include <string>

namespace flowarrest::sim {

class CellDriver {
  public:
    virtual ~CellDriver() = default;
    // Advances cell.velocity_gradient() by half a step of length dt/2. stress is the
    // symmetrised Cauchy stress of the current state; zero unless needs_stress() is true.
    virtual void half_kick(Cell& cell, const Mat3& stress, double dt) = 0;
    // Whether half_kick needs the measured stress (which costs a kinetic-stress sum).
    virtual bool needs_stress() const { return false; }
    // Called after the cell was reduced, h -> h M (for drivers that keep a reference cell).
    virtual void on_lattice_reduction(const Mat3i& /*M*/) {}
    virtual std::string name() const = 0;
};

// A constant velocity gradient, like LAMMPS fix deform with remap v: steady simple shear
// (L = rate e_x e_y^T, so v_x = rate y), affine compression (L = -rate I), or any
// upper-triangular L.
class PrescribedDeformation final : public CellDriver {
  public:
    explicit PrescribedDeformation(const Mat3& velocity_gradient);
    static PrescribedDeformation simple_shear_xy(double rate);
    static PrescribedDeformation isotropic(double volumetric_rate_per_axis);
    static PrescribedDeformation none() { return PrescribedDeformation(Mat3::Zero()); }

    void half_kick(Cell& cell, const Mat3& stress, double dt) override;
    std::string name() const override { return "prescribed"; }
    const Mat3& velocity_gradient() const { return L_; }

  private:
    Mat3 L_;
};

} // namespace flowarrest::sim

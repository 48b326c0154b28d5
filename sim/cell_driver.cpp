#include "sim/cell_driver.hpp"

namespace flowarrest::sim {

PrescribedDeformation::PrescribedDeformation(const Mat3& velocity_gradient)
    : L_(velocity_gradient) {
    // Cell::set_velocity_gradient checks the shape when the driver is first used; check here
    // too so that a bad driver fails at construction.
    Cell probe;
    probe.set_velocity_gradient(L_);
}

PrescribedDeformation PrescribedDeformation::simple_shear_xy(double rate) {
    Mat3 L = Mat3::Zero();
    L(0, 1) = rate;
    return PrescribedDeformation(L);
}

PrescribedDeformation PrescribedDeformation::isotropic(double rate_per_axis) {
    return PrescribedDeformation(rate_per_axis * Mat3::Identity());
}

void PrescribedDeformation::half_kick(Cell& cell, const Mat3& /*stress*/, double /*dt*/) {
    cell.set_velocity_gradient(L_);
}

} // namespace flowarrest::sim

#include "sim/cell_dynamics.hpp"

#include "common/errors.hpp"

#include <cmath>
#include <sstream>

namespace flowarrest::sim {

const char* to_string(ReferencePolicy p) {
    switch (p) {
    case ReferencePolicy::flip_consistent:
        return "flip_consistent";
    case ReferencePolicy::fixed:
        return "fixed";
    case ReferencePolicy::reset_every:
        return "reset_every";
    case ReferencePolicy::current:
        return "current";
    }
    return "unknown";
}

std::vector<std::string> CellDynamicsParams::validate() const {
    std::vector<std::string> problems;
    auto say = [&](const char* name, double v, const char* req) {
        problems.push_back(must_be(name, v, req));
    };
    if (!applied_stress.allFinite())
        problems.push_back("applied stress has a non-finite entry");
    else if ((applied_stress - applied_stress.transpose()).cwiseAbs().maxCoeff() > 0.0)
        problems.push_back("applied stress must be symmetric");
    if (!(std::isfinite(mass_w) && mass_w > 0.0))
        say("cell mass W", mass_w, "> 0");
    if (!(std::isfinite(damping) && damping >= 0.0))
        say("cell damping", damping, ">= 0");
    if (reference == ReferencePolicy::reset_every && reset_interval < 1)
        say("reference reset interval", static_cast<double>(reset_interval), ">= 1");
    return problems;
}

Mat3 CellDynamicsParams::paper_stress(double p_a, double tau_a) {
    Mat3 s = p_a * Mat3::Identity();
    s(0, 1) = s(1, 0) = tau_a;
    return s;
}

ParrinelloRahman::ParrinelloRahman(const CellDynamicsParams& params, const Mat3& reference_cell)
    : params_(params), p_a_(params.applied_stress.trace() / 3.0) {
    throw_if_invalid(params_.validate());
    throw_if_invalid(Cell::validate(reference_cell));
    set_reference(reference_cell);
}

void ParrinelloRahman::set_reference(const Mat3& h0) {
    h0_ = h0;
    const Mat3 h0_inv = h0.inverse();
    const double v0 = h0(0, 0) * h0(1, 1) * h0(2, 2);
    sigma_pk2_ =
        v0 * h0_inv * (params_.applied_stress - p_a_ * Mat3::Identity()) * h0_inv.transpose();
    sigma_pk2_ = 0.5 * (sigma_pk2_ + sigma_pk2_.transpose()); // exact symmetry
}

Mat3 ParrinelloRahman::driving_force(const Cell& cell, const Mat3& stress) const {
    const Mat3& h = cell.h();
    Mat3 deviatoric_target;
    if (params_.reference == ReferencePolicy::current)
        deviatoric_target = cell.volume() * (params_.applied_stress - p_a_ * Mat3::Identity());
    else
        deviatoric_target = h * sigma_pk2_ * h.transpose();
    Mat3 force = cell.volume() * (stress - p_a_ * Mat3::Identity()) - deviatoric_target;
    force(1, 0) = force(2, 0) = force(2, 1) = 0.0; // h stays upper-triangular: no rotation
    return force;
}

void ParrinelloRahman::half_kick(Cell& cell, const Mat3& stress, double dt) {
    if (params_.reference == ReferencePolicy::reset_every &&
        half_kicks_ % (2 * params_.reset_interval) == 0 && half_kicks_ > 0)
        set_reference(cell.h());
    ++half_kicks_;
    Mat3 L = cell.velocity_gradient() + (0.5 * dt / params_.mass_w) * driving_force(cell, stress);
    if (params_.damping > 0.0)
        L *= std::exp(-0.5 * dt * params_.damping);
    if (!L.allFinite())
        throw NumericalError("cell velocity gradient became non-finite (blown-up run)");
    cell.set_velocity_gradient(L);
}

void ParrinelloRahman::on_lattice_reduction(const Mat3i& M) {
    // P1 keeps F = h h0^-1 invariant; P2 and P3 leave h0 alone (LAMMPS does not touch h0_inv
    // in pre_exchange), so the driving force jumps at each flip.
    if (params_.reference == ReferencePolicy::flip_consistent)
        set_reference(h0_ * M.cast<double>());
}

double ParrinelloRahman::cell_potential_energy(const Cell& cell) const {
    const Mat3& h = cell.h();
    return 0.5 * (sigma_pk2_ * h.transpose() * h).trace() + p_a_ * cell.volume();
}

double ParrinelloRahman::cell_kinetic_energy(const Cell& cell) const {
    const Mat3& L = cell.velocity_gradient();
    return 0.5 * params_.mass_w * L.squaredNorm(); // lower triangle is zero
}

} // namespace flowarrest::sim

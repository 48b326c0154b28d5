#include "sim/cell_dynamics.hpp"

#include "common/errors.hpp"

#include <cmath>
#include <optional>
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

const char* to_string(ControlMode m) {
    switch (m) {
    case ControlMode::pk2:
        return "pk2";
    case ControlMode::cauchy:
        return "cauchy";
    case ControlMode::mixed:
        return "mixed";
    }
    return "unknown";
}

const char* to_string(VolumeQuench q) {
    switch (q) {
    case VolumeQuench::off:
        return "off";
    case VolumeQuench::first:
        return "first";
    case VolumeQuench::always:
        return "always";
    }
    return "unknown";
}

std::optional<VolumeQuench> volume_quench_from_string(const std::string& s) {
    for (auto q : {VolumeQuench::off, VolumeQuench::first, VolumeQuench::always})
        if (s == to_string(q))
            return q;
    return std::nullopt;
}

std::optional<ControlMode> control_mode_from_string(const std::string& s) {
    for (auto m : {ControlMode::pk2, ControlMode::cauchy, ControlMode::mixed})
        if (s == to_string(m))
            return m;
    return std::nullopt;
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
    if (!(std::isfinite(volume_mass_w) && volume_mass_w >= 0.0))
        say("volume cell mass", volume_mass_w, ">= 0 (0: the cell mass W)");
    if (!(std::isfinite(volume_damping) && volume_damping >= 0.0))
        say("volume damping", volume_damping, ">= 0");
    if (volume_quench_count < 1)
        say("volume quench count", static_cast<double>(volume_quench_count), ">= 1");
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
    // Same mass, no drag, no quench: the plain kick, bit-identical to runs made before the
    // isotropic mode had parameters of its own.
    volume_mode_separate_ = volume_mass() != params_.mass_w || params_.volume_damping > 0.0 ||
                            params_.volume_quench != VolumeQuench::off;
    quench_remaining_ = params_.volume_quench == VolumeQuench::off     ? 0
                        : params_.volume_quench == VolumeQuench::first ? params_.volume_quench_count
                                                                       : 1; // always: stays armed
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
    const double V = cell.volume();
    Mat3 force;
    if (params_.control == ControlMode::pk2) {
        Mat3 deviatoric_target;
        if (params_.reference == ReferencePolicy::current)
            deviatoric_target = V * (params_.applied_stress - p_a_ * Mat3::Identity());
        else
            deviatoric_target = h * sigma_pk2_ * h.transpose();
        force = V * (stress - p_a_ * Mat3::Identity()) - deviatoric_target;
    } else {
        force = V * (stress - params_.applied_stress);
    }
    force(1, 0) = force(2, 0) = force(2, 1) = 0.0; // h stays upper-triangular: no rotation
    if (params_.control == ControlMode::mixed) {
        // Projection onto span{I, e_x e_y^T} (Frobenius): the mean of the diagonal drives
        // the volume, sigma_xy - tau_a the tilt; the rest of the shape is held.
        const double iso = force.trace() / 3.0;
        const double xy = force(0, 1);
        force = iso * Mat3::Identity();
        force(0, 1) = xy;
    }
    return force;
}

double ParrinelloRahman::volume_mass() const {
    return params_.volume_mass_w > 0.0 ? params_.volume_mass_w : params_.mass_w;
}

void ParrinelloRahman::half_kick(Cell& cell, const Mat3& stress, double dt) {
    if (params_.control == ControlMode::pk2 && params_.reference == ReferencePolicy::reset_every &&
        half_kicks_ % (2 * params_.reset_interval) == 0 && half_kicks_ > 0)
        set_reference(cell.h());
    ++half_kicks_;
    const Mat3 force = driving_force(cell, stress);
    Mat3 L = cell.velocity_gradient();
    if (volume_mode_separate_) {
        // The isotropic mode e = tr L / 3 and the rest of L, each with its own mass.
        const double force_iso = force.trace() / 3.0;
        double e = L.trace() / 3.0;
        Mat3 rest = L - e * Mat3::Identity();
        rest += (0.5 * dt / params_.mass_w) * (force - force_iso * Mat3::Identity());
        e += (0.5 * dt / volume_mass()) * force_iso;
        // The drag waits for a first quench that is still armed: the free collapse stays
        // free, the jammed packing's volume mode (which otherwise rings on) is damped.
        const bool collapse_pending =
            params_.volume_quench == VolumeQuench::first && quench_remaining_ > 0;
        if (params_.volume_damping > 0.0 && !collapse_pending) {
            const double damped = e * std::exp(-0.5 * dt * params_.volume_damping);
            damping_impulse_ += volume_mass() * (damped - e);
            e = damped;
        }
        if (quench_remaining_ > 0 && e * force_iso < 0.0) {
            quench_impulse_ -= volume_mass() * e;
            e = 0.0;
            if (params_.volume_quench == VolumeQuench::first)
                --quench_remaining_;
        }
        L = rest + e * Mat3::Identity();
    } else {
        L += (0.5 * dt / params_.mass_w) * force;
    }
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
    // Under Cauchy and mixed control only the pressure has a potential, p_a V; the shear work
    // V tau_a gamma_dot is no exact differential (V varies), so H is conserved for tau_a = 0.
    if (params_.control != ControlMode::pk2)
        return p_a_ * cell.volume();
    const Mat3& h = cell.h();
    return 0.5 * (sigma_pk2_ * h.transpose() * h).trace() + p_a_ * cell.volume();
}

double ParrinelloRahman::cell_kinetic_energy(const Cell& cell) const {
    const Mat3& L = cell.velocity_gradient(); // lower triangle is zero
    const double e = L.trace() / 3.0;
    const Mat3 rest = L - e * Mat3::Identity();
    return 0.5 * params_.mass_w * rest.squaredNorm() + 0.5 * volume_mass() * 3.0 * e * e;
}

} // namespace flowarrest::sim

#include "support/reference_forces.hpp"

#include <cmath>

namespace flowarrest::testing {

using namespace sim;

ReferenceForces reference_forces(const ContactParams& params, const Cell& cell, const Particles& p,
                                 double dt, int image_range) {
    const std::size_t n = p.size();
    ReferenceForces out;
    out.force.assign(n, Vec3::Zero());
    out.torque.assign(n, Vec3::Zero());
    const Mat3& h = cell.h();
    const Mat3& L = cell.velocity_gradient();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
            for (int a = -image_range; a <= image_range; ++a)
                for (int b = -image_range; b <= image_range; ++b)
                    for (int c = -image_range; c <= image_range; ++c) {
                        const Vec3 r_ij = h * (p.s[i] - p.s[j] - Vec3(a, b, c));
                        const double r = r_ij.norm();
                        const double radius_sum = p.radius[i] + p.radius[j];
                        if (r >= radius_sum)
                            continue;
                        ContactGeometry g;
                        g.r = r;
                        g.n = r_ij / r;
                        g.delta = radius_sum - r;
                        g.v_ij = p.u[i] - p.u[j] + L * r_ij;
                        g.omega_i = p.omega[i];
                        g.omega_j = p.omega[j];
                        g.radius_i = p.radius[i];
                        g.radius_j = p.radius[j];
                        g.m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
                        Vec3 f;
                        if (params.frictional()) {
                            TangentialSpring spring;
                            const ContactForce cf = contact_force(params, g, spring, dt);
                            f = cf.force;
                            out.torque[i] -= cf.arm_i * cf.n_cross_ft;
                            out.torque[j] -= cf.arm_j * cf.n_cross_ft;
                        } else {
                            f = normal_contact_force(params, g);
                        }
                        out.force[i] += f;
                        out.force[j] -= f;
                        out.virial += r_ij * f.transpose();
                        out.contacts.insert({static_cast<int>(i), static_cast<int>(j)});
                    }
        }
    }
    return out;
}

} // namespace flowarrest::testing

#pragma once
// contact_model: the force of one contact (Silbert et al., PRE 64, 051302, 2001; the same
// equations as LAMMPS pair gran/hooke/history). Knows nothing of particles, neighbor lists,
// the cell or files: geometry, parameters and the tangential spring come in as arguments.
//
// Conventions (docs/method.md section 3): n points from j to i, delta = R_i + R_j - |r_ij| > 0,
// v_ij is the full relative velocity of the centres (i minus j), forces are those on i.
#include "sim/types.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace flowarrest::sim {

// Where the tangential force acts when it makes a torque.
enum class TorqueArm {
    radius,        // at distance R_i from centre i (LAMMPS gran/hooke/history)
    contact_point, // at R_i - delta/2, the middle of the overlap; conserves angular momentum
};
const char* to_string(TorqueArm a); // "radius" or "contact_point"


struct ContactParams {
    double k_n = 1.0;        // normal spring stiffness, k_n (unit of force per length)
    double k_t = 2.0 / 7.0;  // tangential spring stiffness (Silbert 2001: 2/7 k_n)
    double gamma_n = 0.1118; // normal damping rate, 1/time; F = -m_eff gamma_n v_n
    double gamma_t = 0.0559; // tangential damping rate, 1/time (LAMMPS default gamma_n/2)
    double mu_s = 0.5;       // Coulomb friction coefficient, >= 0; 0 = frictionless
    TorqueArm torque_arm = TorqueArm::radius;

    bool frictional() const { return mu_s > 0.0; }
    std::vector<std::string> validate() const;
};

// Duration of a head-on contact of reduced mass m_eff under the damped linear springs: pi /
// omega with omega^2 = max(k_n, 7/2 k_t) / m_eff - gamma_n^2 / 4 (the tangential mode of two
// solid spheres with the radius arm has effective mass 2/7 m_eff). Infinite when overdamped.
double contact_duration(const ContactParams& contact, double m_eff);

// Geometry and kinematics of one overlapping pair.
struct ContactGeometry {
    Vec3 n;       // unit normal, from j to i
    double r;     // centre distance |r_ij|
    double delta; // overlap R_i + R_j - r, > 0
    Vec3 v_ij;    // relative velocity of the centres, including the affine part L r_ij
    Vec3 omega_i, omega_j;
    double radius_i, radius_j;
    double m_eff; // m_i m_j / (m_i + m_j)
};

// Tangential spring of one contact, stored in the lab frame for the pair (i, j) with i < j.
// The spring of (j, i) is minus this one.
struct TangentialSpring {
    Vec3 xi = Vec3::Zero();
};

struct ContactForce {
    Vec3 force;      // total force on i (force on j is minus this)
    Vec3 n_cross_ft; // n x F_t; torque on i is -a_i n x F_t and on j is -a_j n x F_t
    double arm_i, arm_j;
    bool sliding; // the Coulomb cap was active this step
};

inline double torque_arm_length(TorqueArm arm, double radius, double delta) {
    return arm == TorqueArm::radius ? radius : radius - 0.5 * delta;
}

// Normal force only: the frictionless model keeps no tangential state.
// Both force functions sit in the innermost loop and are always inlined.
[[gnu::always_inline]] inline Vec3 normal_contact_force(const ContactParams& p,
                                                        const ContactGeometry& g) {
    const double v_n = g.v_ij.dot(g.n);
    return (p.k_n * g.delta - g.m_eff * p.gamma_n * v_n) * g.n;
}

// Full frictional force; updates the tangential spring by one step of length dt.
[[gnu::always_inline]] inline ContactForce contact_force(const ContactParams& p,
                                                         const ContactGeometry& g,
                                                         TangentialSpring& spring, double dt) {
    const double v_n = g.v_ij.dot(g.n);
    const double f_n = p.k_n * g.delta - g.m_eff * p.gamma_n * v_n;
    const double arm_i = torque_arm_length(p.torque_arm, g.radius_i, g.delta);
    const double arm_j = torque_arm_length(p.torque_arm, g.radius_j, g.delta);

    const Vec3 v_t = g.v_ij - v_n * g.n;
    const Vec3 v_tr = v_t + g.n.cross(arm_i * g.omega_i + arm_j * g.omega_j);

    // Increment, then project onto the current tangent plane (LAMMPS gran/hooke/history).
    spring.xi += v_tr * dt;
    spring.xi -= spring.xi.dot(g.n) * g.n;

    Vec3 f_t = -p.k_t * spring.xi - g.m_eff * p.gamma_t * v_tr;
    const double f_t_sq = f_t.squaredNorm();
    const double cap = p.mu_s * std::abs(f_n);
    bool sliding = false;
    if (f_t_sq > cap * cap) {
        // Coulomb cap: rescale the force and set the spring to the length that gives it.
        const double ratio = cap / std::sqrt(f_t_sq);
        const Vec3 damping_part = (g.m_eff * p.gamma_t / p.k_t) * v_tr;
        spring.xi = ratio * (spring.xi + damping_part) - damping_part;
        f_t *= ratio;
        sliding = true;
    }
    return {f_n * g.n + f_t, g.n.cross(f_t), arm_i, arm_j, sliding};
}

} // namespace flowarrest::sim

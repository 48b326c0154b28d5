#include "sim/integrator.hpp"

#include "common/errors.hpp"

#include "sim/parallel.hpp"

#include <atomic>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace flowarrest::sim {

DriftPlan plan_drift(const Cell& cell, double dt, long step) {
    const Mat3& L = cell.velocity_gradient();
    DriftPlan plan;
    plan.h_new = cell.h();
    plan.h_mid_inv = cell.h_inv();
    if (!L.isZero(0.0)) {
        const Mat3 h_mid = exp_upper_triangular(L, 0.5 * dt) * cell.h();
        plan.h_mid_inv = h_mid.inverse();
        plan.h_new = exp_upper_triangular(L, dt) * cell.h();
        if (!Cell::validate(plan.h_new).empty())
            throw NumericalError("step " + std::to_string(step) +
                                 ": cell matrix h became non-finite or inverted (blown-up run)");
        plan.moves_cell = true;
    }
    return plan;
}

// The unfused reference of kick_and_drift's drift (Eigen's products; the tests compare them).
void drift(Particles& p, Cell& cell, double dt, long step) {
    const DriftPlan plan = plan_drift(cell, dt, step);
    if (plan.moves_cell)
        cell.set_h(plan.h_new);
    const Mat3 h = cell.h();
    const Mat3 step_map = dt * plan.h_mid_inv;
    for_blocks(static_cast<std::int64_t>(p.size()), [&](std::int64_t begin, std::int64_t end) {
        for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
            p.s[i] += step_map * p.u[i];
            p.x[i] = h * p.s[i];
        }
    });
}

namespace {

// The fused passes in components over the Vec3 arrays (three doubles each, contiguous), with
// the branches hoisted into template parameters: written this way GCC vectorises the loop
// across particles (interleaved loads of the x, y, z components), which Eigen's one-vector
// 3x3 products do not (each particle's chain of four products is then latency-bound:
// docs/performance.md, "Fused passes").
static_assert(sizeof(Vec3) == 3 * sizeof(double), "the loops read Vec3 arrays as doubles");

struct Matrix9 {
    double a00, a01, a02, a10, a11, a12, a20, a21, a22;
    explicit Matrix9(const Mat3& m)
        : a00(m(0, 0)), a01(m(0, 1)), a02(m(0, 2)), a10(m(1, 0)), a11(m(1, 1)), a12(m(1, 2)),
          a20(m(2, 0)), a21(m(2, 1)), a22(m(2, 2)) {}
};

// One particle's half kick, the body every pass shares: u_i <- E (E u_i + c F_i) (affine
// cell) or u_i + c F_i, with c = (dt/2)/m_i, and omega_i += (dt/2) T_i / I_i; the new u_i is
// also left in ux, uy, uz. Always inlined, so that the caller's loop still vectorises.
template <bool Affine, bool Rotate>
[[gnu::always_inline]] inline void
kick_one(double* __restrict u, double* __restrict omega, const double* __restrict force,
         const double* __restrict torque, const double* __restrict inv_mass,
         const double* __restrict inv_inertia, std::int64_t i, const Matrix9& E, double half_dt,
         double& ux, double& uy, double& uz) {
    const std::int64_t k = 3 * i;
    const double c = half_dt * inv_mass[i];
    ux = u[k];
    uy = u[k + 1];
    uz = u[k + 2];
    if constexpr (Affine) {
        const double vx = E.a00 * ux + E.a01 * uy + E.a02 * uz + c * force[k];
        const double vy = E.a10 * ux + E.a11 * uy + E.a12 * uz + c * force[k + 1];
        const double vz = E.a20 * ux + E.a21 * uy + E.a22 * uz + c * force[k + 2];
        ux = E.a00 * vx + E.a01 * vy + E.a02 * vz;
        uy = E.a10 * vx + E.a11 * vy + E.a12 * vz;
        uz = E.a20 * vx + E.a21 * vy + E.a22 * vz;
    } else {
        ux += c * force[k];
        uy += c * force[k + 1];
        uz += c * force[k + 2];
    }
    u[k] = ux;
    u[k + 1] = uy;
    u[k + 2] = uz;
    if constexpr (Rotate) {
        const double ci = half_dt * inv_inertia[i];
        omega[k] += ci * torque[k];
        omega[k + 1] += ci * torque[k + 1];
        omega[k + 2] += ci * torque[k + 2];
    }
}

// The loop itself: the arrays as __restrict parameters and the matrices by value (a
// reference could alias the stores, which kept GCC from vectorising: "no vectype"). Never
// inlined: inlined into its caller, the parameters' __restrict and copies are lost and the
// loop runs scalar again (measured: integration 0.23 s against 0.095 s at N = 1e3).
// |h (s - s_ref)|^2 for one particle, in the kernels' component form.
[[gnu::always_inline]] inline double displacement_sq(const Matrix9& h, double sx, double sy,
                                                     double sz, const double* s_ref) {
    const double dx = sx - s_ref[0], dy = sy - s_ref[1], dz = sz - s_ref[2];
    const double rx = h.a00 * dx + h.a01 * dy + h.a02 * dz;
    const double ry = h.a10 * dx + h.a11 * dy + h.a12 * dz;
    const double rz = h.a20 * dx + h.a21 * dy + h.a22 * dz;
    return rx * rx + ry * ry + rz * rz;
}

// Checks: 0 none, 1 the full list's test (against s0), 2 also the inner list's (against s1).
// Returns bit 0 when the full list's limit was passed, bit 1 when the inner list's was.
template <bool Affine, bool Rotate, int Checks>
[[gnu::noinline]] int kick_and_drift_kernel(double* __restrict u, double* __restrict omega,
                           double* __restrict s, double* __restrict x,
                           const double* __restrict force, const double* __restrict torque,
                           const double* __restrict inv_mass,
                           const double* __restrict inv_inertia, const double* __restrict s0,
                           const double* __restrict s1, std::int64_t begin, std::int64_t end,
                           const Matrix9 E, const Matrix9 step_map, const Matrix9 h,
                           const double half_dt, const double limit_sq,
                           const double inner_limit_sq) {
    int exceeded = 0;
    int inner_exceeded = 0;
    for (std::int64_t i = begin; i < end; ++i) {
        const std::int64_t k = 3 * i;
        double ux, uy, uz;
        kick_one<Affine, Rotate>(u, omega, force, torque, inv_mass, inv_inertia, i, E, half_dt,
                                 ux, uy, uz);
        const double sx = s[k] + (step_map.a00 * ux + step_map.a01 * uy + step_map.a02 * uz);
        const double sy = s[k + 1] + (step_map.a10 * ux + step_map.a11 * uy + step_map.a12 * uz);
        const double sz = s[k + 2] + (step_map.a20 * ux + step_map.a21 * uy + step_map.a22 * uz);
        s[k] = sx;
        s[k + 1] = sy;
        s[k + 2] = sz;
        x[k] = h.a00 * sx + h.a01 * sy + h.a02 * sz;
        x[k + 1] = h.a10 * sx + h.a11 * sy + h.a12 * sz;
        x[k + 2] = h.a20 * sx + h.a21 * sy + h.a22 * sz;
        if constexpr (Checks >= 1)
            exceeded |= displacement_sq(h, sx, sy, sz, s0 + k) > limit_sq ? 1 : 0;
        if constexpr (Checks >= 2)
            inner_exceeded |= displacement_sq(h, sx, sy, sz, s1 + k) > inner_limit_sq ? 1 : 0;
    }
    return exceeded | (inner_exceeded << 1);
}

// f(begin, end) over [0, n) in for_blocks' blocks, f called from a plain loop so that GCC
// vectorises it (an OpenMP pragma on the loop itself had kept it scalar inside the outlined
// function). Each particle's update is independent, so the result does not depend on the
// thread count. Returns the bitwise or of what the calls returned.
template <class RangeFunction>
int in_thread_blocks(std::int64_t n, RangeFunction f) {
    std::atomic<int> any{0};
    for_blocks(n, [&](std::int64_t begin, std::int64_t end) {
        any.fetch_or(static_cast<int>(f(begin, end)), std::memory_order_relaxed);
    });
    return any.load(std::memory_order_relaxed);
}

// Calls f with the two flags as compile-time constants (std::bool_constant), so that each
// combination is its own loop without branches.
template <class Function>
decltype(auto) with_flags(bool affine, bool rotate, Function f) {
    using T = std::true_type;
    using F = std::false_type;
    if (affine)
        return rotate ? f(T{}, T{}) : f(T{}, F{});
    return rotate ? f(F{}, T{}) : f(F{}, F{});
}

// Adds particle i's m u u^T to the running sum k, in the one order every path uses (no
// reassociation: -ffp-contract=off, no -ffast-math): the same sum as kinetic_stress_sum's.
[[gnu::always_inline]] inline void add_kinetic(double (&k)[9], double m, double ux, double uy,
                                               double uz) {
    const double mx = m * ux, my = m * uy, mz = m * uz;
    k[0] += mx * ux;
    k[1] += mx * uy;
    k[2] += mx * uz;
    k[3] += my * ux;
    k[4] += my * uy;
    k[5] += my * uz;
    k[6] += mz * ux;
    k[7] += mz * uy;
    k[8] += mz * uz;
}

void from_matrix(const Mat3& m, double (&k)[9]) {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            k[3 * r + c] = m(r, c);
}

Mat3 to_matrix(const double (&k)[9]) {
    Mat3 sum;
    sum << k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8];
    return sum;
}

// The second half kick over [begin, end) with the kinetic sum, continued from `running` (the
// sum over the particles before begin), in particle order (never inlined, as above).
template <bool Affine, bool Rotate>
[[gnu::noinline]] Mat3 kick_and_sum_loop(double* __restrict u, double* __restrict omega,
                       const double* __restrict force, const double* __restrict torque,
                       const double* __restrict mass, const double* __restrict inv_mass,
                       const double* __restrict inv_inertia, std::int64_t begin,
                       std::int64_t end, const Matrix9& E, double half_dt, const Mat3& running) {
    double k[9];
    from_matrix(running, k);
    for (std::int64_t i = begin; i < end; ++i) {
        double ux, uy, uz;
        kick_one<Affine, Rotate>(u, omega, force, torque, inv_mass, inv_inertia, i, E, half_dt,
                                 ux, uy, uz);
        add_kinetic(k, mass[i], ux, uy, uz);
    }
    return to_matrix(k);
}

// The kinetic sum alone over [begin, end), continued from `running`.
[[gnu::noinline]] Mat3 kinetic_sum_loop(const double* __restrict u, const double* __restrict mass,
                                        std::int64_t begin, std::int64_t end, const Mat3& running) {
    double k[9];
    from_matrix(running, k);
    for (std::int64_t i = begin; i < end; ++i)
        add_kinetic(k, mass[i], u[3 * i], u[3 * i + 1], u[3 * i + 2]);
    return to_matrix(k);
}

// The half kick alone (kick_particles), in the same form (and never inlined, as above).
template <bool Affine, bool Rotate>
[[gnu::noinline]] void kick_kernel(double* __restrict u, double* __restrict omega, const double* __restrict force,
                 const double* __restrict torque, const double* __restrict inv_mass,
                 const double* __restrict inv_inertia, std::int64_t begin, std::int64_t end,
                 const Matrix9 E, const double half_dt) {
    for (std::int64_t i = begin; i < end; ++i) {
        double ux, uy, uz;
        kick_one<Affine, Rotate>(u, omega, force, torque, inv_mass, inv_inertia, i, E, half_dt,
                                 ux, uy, uz);
    }
}

} // namespace

void kick_particles(Particles& p, const Mat3& L, double dt, bool rotate) {
    const double half_dt = 0.5 * dt;
    const Matrix9 E(exp_upper_triangular(-L, 0.25 * dt));
    double* u = p.u.data()->data();
    double* omega = p.omega.data()->data();
    const double* force = p.force.data()->data();
    const double* torque = p.torque.data()->data();
    with_flags(!L.isZero(0.0), rotate, [&](auto affine, auto rot) {
        in_thread_blocks(static_cast<std::int64_t>(p.size()),
                         [&](std::int64_t begin, std::int64_t end) {
                             kick_kernel<affine(), rot()>(u, omega, force, torque,
                                                          p.inv_mass.data(), p.inv_inertia.data(),
                                                          begin, end, E, half_dt);
                             return false;
                         });
    });
}

bool kick_and_drift(Particles& p, Cell& cell, const DriftPlan& plan, double dt, bool rotate,
                    const NeighborList::DisplacementTest& test) {
    return kick_and_drift(p, cell, plan, dt, rotate, test, NeighborList::DisplacementTest{})
        .full;
}

ListChecks kick_and_drift(Particles& p, Cell& cell, const DriftPlan& plan, double dt,
                          bool rotate, const NeighborList::DisplacementTest& test,
                          const NeighborList::DisplacementTest& inner_test) {
    // The kick's matrices come from L, which the drift does not change.
    const Mat3& L = cell.velocity_gradient();
    const double half_dt = 0.5 * dt;
    const Matrix9 E(exp_upper_triangular(-L, 0.25 * dt));
    if (plan.moves_cell)
        cell.set_h(plan.h_new);
    const Matrix9 h(cell.h());
    const Matrix9 step_map(dt * plan.h_mid_inv);
    // Without the full list's test the list is rebuilt anyway, and with it the inner one.
    const int checks = test.rebuild_now ? 0 : (inner_test.rebuild_now ? 1 : 2);
    double* u = p.u.data()->data();
    double* omega = p.omega.data()->data();
    double* s = p.s.data()->data();
    double* x = p.x.data()->data();
    const double* force = p.force.data()->data();
    const double* torque = p.torque.data()->data();
    const double* s0 = checks >= 1 ? test.s_at_build->data()->data() : nullptr;
    const double* s1 = checks >= 2 ? inner_test.s_at_build->data()->data() : nullptr;
    const int passed = with_flags(!L.isZero(0.0), rotate, [&](auto affine, auto rot) {
        return in_thread_blocks(
            static_cast<std::int64_t>(p.size()), [&](std::int64_t begin, std::int64_t end) {
                const auto run = [&](auto checks_constant) {
                    return kick_and_drift_kernel<affine(), rot(), decltype(checks_constant)::value>(
                        u, omega, s, x, force, torque, p.inv_mass.data(), p.inv_inertia.data(),
                        s0, s1, begin, end, E, step_map, h, half_dt, test.limit_sq,
                        inner_test.limit_sq);
                };
                if (checks == 2)
                    return run(std::integral_constant<int, 2>{});
                if (checks == 1)
                    return run(std::integral_constant<int, 1>{});
                return run(std::integral_constant<int, 0>{});
            });
    });
    return {(passed & 1) != 0, (passed & 2) != 0};
}

Mat3 kick_particles_and_kinetic_sum(Particles& p, const Mat3& L, double dt, bool rotate,
                                    bool want_sum) {
    const auto n = static_cast<std::int64_t>(p.size());
    if (!want_sum) {
        kick_particles(p, L, dt, rotate);
        return Mat3::Zero();
    }
    const Matrix9 E(exp_upper_triangular(-L, 0.25 * dt));
    const int threads = n >= kMinParallelItems ? team_threads() : 1;
    return with_flags(!L.isZero(0.0), rotate, [&](auto affine, auto rot) {
        double* const u = p.u.data()->data();
        double* const omega = p.omega.data()->data();
        const double* const force = p.force.data()->data();
        const double* const torque = p.torque.data()->data();
        if (threads == 1)
            return kick_and_sum_loop<affine(), rot()>(u, omega, force, torque, p.mass.data(),
                                                      p.inv_mass.data(), p.inv_inertia.data(),
                                                      0, n, E, 0.5 * dt, Mat3::Zero());
        // Several threads: each kicks its block; the sum stays in particle order (the same
        // bits for any thread count) by passing the running sum along the threads, each adding
        // its own block, which its core has just written, after the one before it.
        std::vector<Mat3> running(static_cast<std::size_t>(threads), Mat3::Zero());
        int used = threads;
        run_team(threads, [&](int t, int count) {
            const auto [begin, end] = team_block(n, t, count);
            const auto me = static_cast<std::size_t>(t);
            if (t == 0) {
                used = count; // 1 when the team was busy
                running[me] = kick_and_sum_loop<affine(), rot()>(
                    u, omega, force, torque, p.mass.data(), p.inv_mass.data(),
                    p.inv_inertia.data(), begin, end, E, 0.5 * dt, Mat3::Zero());
            } else
                kick_kernel<affine(), rot()>(u, omega, force, torque, p.inv_mass.data(),
                                             p.inv_inertia.data(), begin, end, E, 0.5 * dt);
            for (int turn = 1; turn < count; ++turn) {
                team_barrier();
                if (t == turn)
                    running[me] = kinetic_sum_loop(u, p.mass.data(), begin, end, running[me - 1]);
            }
        });
        return running[static_cast<std::size_t>(used - 1)];
    });
}

void update_real_positions(Particles& p, const Cell& cell) {
    const Mat3 h = cell.h();
    for_blocks(static_cast<std::int64_t>(p.size()), [&](std::int64_t begin, std::int64_t end) {
        for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i)
            p.x[i] = h * p.s[i];
    });
}

} // namespace flowarrest::sim

#include "sim/forces.hpp"

#include "sim/parallel.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace flowarrest::sim {

namespace {

// L r in a fixed order of operations. Not Eigen's product: on targets with FMA its vectorised
// path fuses the multiply-adds of some rows (measured: rows 0 and 1 of a 3x3 times a
// 3-vector round as fma(L_i2, r_2, fma(L_i1, r_1, L_i0 r_0)), row 2 as a plain sum), so its
// bits depend on the build; both kernels use this one, the compact kernel lane by lane.
inline Vec3 affine_velocity(const Mat3& L, const Vec3& r) {
    return Vec3((L(0, 0) * r.x() + L(0, 1) * r.y()) + L(0, 2) * r.z(),
                (L(1, 0) * r.x() + L(1, 1) * r.y()) + L(1, 2) * r.z(),
                (L(2, 0) * r.x() + L(2, 1) * r.y()) + L(2, 2) * r.z());
}

// Rows per reduction block: fixed, so that sums do not depend on the thread count.
constexpr std::size_t kRowBlock = 64;

// The reference kernel: one pass over the listed pairs, a branch on contact for each.
// kScatter: add each pair force to both particles at once (one thread). Otherwise store it
// per pair for the gather pass. Both orders of summation are the same (see gather below).
template <bool kFriction, bool kScatter>
void pair_forces_for_rows_reference(const ContactParams& params_in, const Mat3& L_in,
                          const ImageShifts& shifts, const PairList& pairs,
                          std::vector<TangentialSpring>& springs, double dt, const Particles& pt,
                          Particles& pt_out, ForceScratch& scratch, std::size_t row_begin,
                          std::size_t row_end, ForceSums& block_sums) {
    // Local copies: through references the compiler must assume that the force and spring
    // stores alias them, and would reload the parameters and store the sums on every pair.
    const ContactParams params = params_in;
    const Mat3 L = L_in;
    const bool affine = !L.isZero(0.0);
    ForceSums sums = block_sums;
    for (std::size_t i = row_begin; i < row_end; ++i) {
        const Vec3 x_i = pt.x[i];
        const Vec3 u_i = pt.u[i];
        const double r_i = pt.radius[i];
        const double m_i = pt.mass[i];
        // Scatter: i's own row comes after every pair where i is j (those rows are < i).
        Vec3 force_i = Vec3::Zero();
        Vec3 torque_i = Vec3::Zero();
        if constexpr (kScatter) {
            force_i = pt_out.force[i];
            torque_i = pt_out.torque[i];
        }
        const auto p_end = static_cast<std::size_t>(pairs.row_start[i + 1]);
        for (auto p = static_cast<std::size_t>(pairs.row_start[i]); p < p_end; ++p) {
            const auto j = static_cast<std::size_t>(pairs.j[p]);
            const Vec3 r_ij = x_i - pt.x[j] - shifts.shift[pairs.image[p]];
            const double r_sq = r_ij.squaredNorm();
            const double radius_sum = r_i + pt.radius[j];
            if (r_sq >= radius_sum * radius_sum) {
                if constexpr (kFriction)
                    springs[p].xi.setZero(); // contact lost: erase history
                if constexpr (!kScatter) {
                    scratch.pair_force[p].setZero();
                    if constexpr (kFriction) {
                        scratch.pair_torque_i[p].setZero();
                        scratch.pair_torque_j[p].setZero();
                    }
                }
                continue;
            }
            ContactGeometry g;
            g.r = std::sqrt(r_sq);
            g.n = r_ij / g.r;
            g.delta = radius_sum - g.r;
            g.v_ij = u_i - pt.u[j];
            if (affine)
                g.v_ij += affine_velocity(L, r_ij);
            g.m_eff = m_i * pt.mass[j] / (m_i + pt.mass[j]);
            Vec3 force;
            double energy = 0.5 * params.k_n * g.delta * g.delta;
            if constexpr (kFriction) {
                g.omega_i = pt.omega[i];
                g.omega_j = pt.omega[j];
                g.radius_i = r_i;
                g.radius_j = pt.radius[j];
                const ContactForce c = contact_force(params, g, springs[p], dt);
                force = c.force;
                if constexpr (kScatter) {
                    torque_i -= c.arm_i * c.n_cross_ft;
                    pt_out.torque[j] -= c.arm_j * c.n_cross_ft;
                } else {
                    scratch.pair_torque_i[p] = -c.arm_i * c.n_cross_ft;
                    scratch.pair_torque_j[p] = -c.arm_j * c.n_cross_ft;
                }
                sums.sliding += c.sliding ? 1 : 0;
                energy += 0.5 * params.k_t * springs[p].xi.squaredNorm();
            } else {
                force = normal_contact_force(params, g);
            }
            if constexpr (kScatter) {
                force_i += force;
                pt_out.force[j] -= force;
            } else {
                scratch.pair_force[p] = force;
            }
            sums.virial.noalias() += r_ij * force.transpose();
            sums.potential_energy += energy;
            ++sums.contacts;
            const double ratio = g.delta / radius_sum;
            if (ratio > sums.max_overlap_ratio) {
                sums.max_overlap_ratio = ratio;
                sums.max_overlap_i = static_cast<int>(i);
                sums.max_overlap_j = static_cast<int>(j);
            }
        }
        if constexpr (kScatter) {
            pt_out.force[i] = force_i;
            if constexpr (kFriction)
                pt_out.torque[i] = torque_i;
        }
    }
    block_sums = sums;
}

// The compacting kernel (the default). Pass 1 runs over the block's listed pairs without a
// branch: it computes r_ij and keeps the touching pairs in a compact list (about half of the
// listed pairs touch in a dense packing, so the reference kernel's contact branch is
// mispredicted often). Pass 2 computes the contact forces over that list. Contacts stay in
// pair order, so every sum is taken in the reference kernel's order: the results are the
// same bit for bit.
// What pass 2b does with each contact's force and torque: add them to both particles (one
// thread), or, on several threads (`owned`), add them to those of the rows' owner's particles
// that no earlier thread's pair reaches, noting the contacts whose j lies beyond the rows'
// owner (`outgoing`) and those with a side left for after the barrier (`deferred`).
enum class Pass2b { scatter, owned };

// kEnergy: sum the elastic energy of the contacts (ForceScratch::potential_energy).
template <bool kFriction, Pass2b kMode, bool kEnergy>
void pair_forces_for_rows_compact(const ContactParams& params_in, const Mat3& L_in,
                                  const ImageShifts& shifts, const PairList& pairs,
                                  std::vector<TangentialSpring>& springs, double dt,
                                  const Particles& pt, Particles& pt_out, ForceScratch& scratch,
                                  std::size_t row_begin, std::size_t row_end,
                                  ForceSums& block_sums, std::size_t buffer_begin = 0,
                                  std::size_t owner_end = 0,
                                  std::vector<HeldContact>* outgoing = nullptr,
                                  std::vector<HeldContact>* deferred = nullptr,
                                  const std::uint8_t* incoming = nullptr) {
    constexpr bool kScatter = kMode == Pass2b::scatter;
    const ContactParams params = params_in;
    const Mat3 L = L_in;
    const bool affine = !L.isZero(0.0);
    ForceSums sums = block_sums;
    // The compact list of this block lives in [buffer_begin, buffer_begin + count) of the
    // scratch arrays: one block's room per thread, reused by its next block, so that the
    // per-contact arrays stay in the core's cache instead of streaming through memory.
    const std::size_t p_begin = buffer_begin;
    std::int32_t* const touch_pair = scratch.touch_pair.data();
    std::int32_t* const touch_row = scratch.touch_row.data();
    Vec3* const touch_r = scratch.touch_r.data();
    double* const touch_r_sq = scratch.touch_r_sq.data();
    const std::int32_t* const pair_j = pairs.j.data();
    const std::uint8_t* const pair_image = pairs.image.data();
    const Vec3* const x = pt.x.data();
    const double* const radius = pt.radius.data();
    std::size_t k = p_begin;
    for (std::size_t i = row_begin; i < row_end; ++i) {
        const Vec3 x_i = x[i];
        const double r_i = radius[i];
        const auto row_end_p = static_cast<std::size_t>(pairs.row_start[i + 1]);
        for (auto p = static_cast<std::size_t>(pairs.row_start[i]); p < row_end_p; ++p) {
            const auto j = static_cast<std::size_t>(pair_j[p]);
            const Vec3 r_ij = x_i - x[j] - shifts.shift[pair_image[p]];
            const double r_sq = r_ij.squaredNorm();
            const double radius_sum = r_i + radius[j];
            const bool touching = !(r_sq >= radius_sum * radius_sum);
            touch_pair[k] = static_cast<std::int32_t>(p);
            touch_row[k] = static_cast<std::int32_t>(i);
            touch_r[k] = r_ij;
            touch_r_sq[k] = r_sq;
            k += static_cast<std::size_t>(touching);
            if constexpr (kFriction) {
                // Contact lost: erase history. A bit mask, not a select: GCC turns a select
                // back into the branch this pass exists to avoid. Keeps +0.0 exactly.
                const std::uint64_t keep = 0 - static_cast<std::uint64_t>(touching);
                double* const xi = springs[p].xi.data();
                for (int c = 0; c < 3; ++c)
                    xi[c] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(xi[c]) & keep);
            }
        }
    }
    const std::size_t k_end = k;
    // Pass 2a: the contact forces over the compact list, vectorised (omp simd): plain doubles
    // gathered from the particle arrays, each operation in the order of contact_force(), so
    // that every lane rounds as the reference kernel does. Results go to per-contact arrays.
    double* const out_f = scratch.touch_force.data();  // 3 per contact
    double* const out_t = scratch.touch_torque.data(); // n x F_t, 3 per contact
    double* const out_arm = scratch.touch_arm.data();  // arm_i, arm_j
    double* const out_e = scratch.touch_energy.data();
    double* const out_ratio = scratch.touch_ratio.data();
    std::int32_t* const out_slide = scratch.touch_sliding.data();
    double* const out_xi = scratch.touch_spring.data(); // 3 per contact
    static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(TangentialSpring) == sizeof(Vec3),
                  "the kernel reads Vec3 arrays as packed doubles");
    const auto* const u = reinterpret_cast<const double*>(pt.u.data());
    const auto* const w = reinterpret_cast<const double*>(pt.omega.data());
    const double* const mass = pt.mass.data();
    const auto* const rv = reinterpret_cast<const double*>(touch_r);
    const auto* const xi_all = reinterpret_cast<const double*>(springs.data()); // empty: mu_s = 0
    const double k_n = params.k_n, k_t = params.k_t, gamma_n = params.gamma_n,
                 gamma_t = params.gamma_t, mu_s = params.mu_s;
    // arm = R - shrink delta: shrink 0 gives R exactly (the radius arm), 0.5 the contact point.
    const double arm_shrink = params.torque_arm == TorqueArm::radius ? 0.0 : 0.5;
    const double L00 = L(0, 0), L01 = L(0, 1), L02 = L(0, 2), L10 = L(1, 0), L11 = L(1, 1),
                 L12 = L(1, 2), L20 = L(2, 0), L21 = L(2, 1), L22 = L(2, 2);
    // The affine term is a template flag: GCC 12 vectorises no select on a loop invariant.
    auto pass_2a = [=](auto affine_flag) {
    constexpr bool kAffine = decltype(affine_flag)::value;
#pragma omp simd
    for (std::size_t q = p_begin; q < k_end; ++q) {
        const auto p = static_cast<std::size_t>(touch_pair[q]);
        const auto i = static_cast<std::size_t>(touch_row[q]);
        const auto j = static_cast<std::size_t>(pair_j[p]);
        const double rx = rv[3 * q], ry = rv[3 * q + 1], rz = rv[3 * q + 2];
        const double radius_sum = radius[i] + radius[j];
        const double r = std::sqrt(touch_r_sq[q]);
        const double nx = rx / r, ny = ry / r, nz = rz / r;
        const double delta = radius_sum - r;
        double vx = u[3 * i] - u[3 * j], vy = u[3 * i + 1] - u[3 * j + 1],
               vz = u[3 * i + 2] - u[3 * j + 2];
        if constexpr (kAffine) {
            vx = vx + ((L00 * rx + L01 * ry) + L02 * rz);
            vy = vy + ((L10 * rx + L11 * ry) + L12 * rz);
            vz = vz + ((L20 * rx + L21 * ry) + L22 * rz);
        }
        const double m_i = mass[i], m_j = mass[j];
        const double m_eff = m_i * m_j / (m_i + m_j);
        double energy = 0.0;
        if constexpr (kEnergy)
            energy = 0.5 * k_n * delta * delta;
        const double v_n = (vx * nx + vy * ny) + vz * nz;
        const double f_n = k_n * delta - m_eff * gamma_n * v_n;
        double fx = f_n * nx, fy = f_n * ny, fz = f_n * nz;
        if constexpr (kFriction) {
            const double arm_i = radius[i] - arm_shrink * delta;
            const double arm_j = radius[j] - arm_shrink * delta;
            const double vtx = vx - v_n * nx, vty = vy - v_n * ny, vtz = vz - v_n * nz;
            const double ox = arm_i * w[3 * i] + arm_j * w[3 * j];
            const double oy = arm_i * w[3 * i + 1] + arm_j * w[3 * j + 1];
            const double oz = arm_i * w[3 * i + 2] + arm_j * w[3 * j + 2];
            const double vrx = vtx + (ny * oz - nz * oy);
            const double vry = vty + (nz * ox - nx * oz);
            const double vrz = vtz + (nx * oy - ny * ox);
            // Indexed, not through a pointer xi_all + 3 p: GCC 12 gathers only the former.
            double sx = xi_all[3 * p] + vrx * dt, sy = xi_all[3 * p + 1] + vry * dt,
                   sz = xi_all[3 * p + 2] + vrz * dt;
            const double sn = (sx * nx + sy * ny) + sz * nz;
            sx = sx - sn * nx;
            sy = sy - sn * ny;
            sz = sz - sn * nz;
            const double damp = m_eff * gamma_t;
            double ftx = -k_t * sx - damp * vrx, fty = -k_t * sy - damp * vry,
                   ftz = -k_t * sz - damp * vrz;
            const double f_t_sq = (ftx * ftx + fty * fty) + ftz * ftz;
            const double cap = mu_s * std::abs(f_n);
            const bool sliding = f_t_sq > cap * cap;
            { // Coulomb cap, applied lane by lane with selects
                const double ratio = cap / std::sqrt(f_t_sq);
                const double dpf = damp / k_t;
                const double dx = dpf * vrx, dy = dpf * vry, dz = dpf * vrz;
                sx = sliding ? ratio * (sx + dx) - dx : sx;
                sy = sliding ? ratio * (sy + dy) - dy : sy;
                sz = sliding ? ratio * (sz + dz) - dz : sz;
                ftx = sliding ? ftx * ratio : ftx;
                fty = sliding ? fty * ratio : fty;
                ftz = sliding ? ftz * ratio : ftz;
            }
            // The new spring goes back to springs[p] in pass 2b: GCC 12 does not vectorise a
            // scattered store, and pairs are unique, so the order does not matter.
            out_xi[3 * q] = sx;
            out_xi[3 * q + 1] = sy;
            out_xi[3 * q + 2] = sz;
            fx = fx + ftx;
            fy = fy + fty;
            fz = fz + ftz;
            out_t[3 * q] = ny * ftz - nz * fty;
            out_t[3 * q + 1] = nz * ftx - nx * ftz;
            out_t[3 * q + 2] = nx * fty - ny * ftx;
            out_arm[2 * q] = arm_i;
            out_arm[2 * q + 1] = arm_j;
            out_slide[q] = sliding ? 1 : 0;
            if constexpr (kEnergy)
                energy = energy + 0.5 * k_t * ((sx * sx + sy * sy) + sz * sz);
        }
        out_f[3 * q] = fx;
        out_f[3 * q + 1] = fy;
        out_f[3 * q + 2] = fz;
        if constexpr (kEnergy)
            out_e[q] = energy;
        out_ratio[q] = delta / radius_sum;
    }
    };
    if (affine)
        pass_2a(std::true_type{});
    else
        pass_2a(std::false_type{});
    // Pass 2b, in contact order: add to the particles (the owned ones only, on several
    // threads) and to the block's sums.
    for (k = p_begin; k < k_end; ++k) {
        const auto p = static_cast<std::size_t>(touch_pair[k]);
        const auto i = static_cast<std::size_t>(touch_row[k]);
        const auto j = static_cast<std::size_t>(pair_j[p]);
        const Vec3 force(out_f[3 * k], out_f[3 * k + 1], out_f[3 * k + 2]);
        // Several threads: i is always the owner's; j may be a later thread's. A particle that
        // an earlier thread's pair reaches gets every term after the barrier, in order.
        bool add_i = true, add_j = true;
        if constexpr (!kScatter) {
            const bool later_j = j >= owner_end;
            add_i = incoming[i] == 0;
            add_j = !later_j && incoming[j] == 0;
            const bool defer = !add_i || (!later_j && !add_j);
            if (later_j || defer) {
                HeldContact held{static_cast<std::int32_t>(i), static_cast<std::int32_t>(j),
                                 {out_f[3 * k], out_f[3 * k + 1], out_f[3 * k + 2]},
                                 {0.0, 0.0, 0.0}, 0.0, 0.0};
                if constexpr (kFriction) {
                    for (std::size_t c = 0; c < 3; ++c)
                        held.n_cross_ft[c] = out_t[3 * k + c];
                    held.arm_i = out_arm[2 * k];
                    held.arm_j = out_arm[2 * k + 1];
                }
                if (later_j)
                    outgoing->push_back(held);
                if (defer)
                    deferred->push_back(held);
            }
        }
        if constexpr (kFriction) {
            const Vec3 n_cross_ft(out_t[3 * k], out_t[3 * k + 1], out_t[3 * k + 2]);
            if (add_i)
                pt_out.torque[i] -= out_arm[2 * k] * n_cross_ft;
            if (add_j)
                pt_out.torque[j] -= out_arm[2 * k + 1] * n_cross_ft;
            sums.sliding += out_slide[k];
            springs[p].xi = Vec3(out_xi[3 * k], out_xi[3 * k + 1], out_xi[3 * k + 2]);
        }
        if (add_i)
            pt_out.force[i] += force;
        if (add_j)
            pt_out.force[j] -= force;
        sums.virial.noalias() += touch_r[k] * force.transpose();
        if constexpr (kEnergy)
            sums.potential_energy += out_e[k];
        ++sums.contacts;
        const double ratio = out_ratio[k];
        if (ratio > sums.max_overlap_ratio) {
            sums.max_overlap_ratio = ratio;
            sums.max_overlap_i = static_cast<int>(i);
            sums.max_overlap_j = static_cast<int>(j);
        }
    }
    block_sums = sums;
}

// Adds a held contact's force and torque to particle i (its row) or j, with the expressions
// of pass 2b's scatter, so that the owners' scatter gives the one-thread bits.
template <bool kFriction>
[[gnu::always_inline]] inline void add_contact_to_i(const HeldContact& c, Particles& pt) {
    const auto i = static_cast<std::size_t>(c.i);
    if constexpr (kFriction) {
        const Vec3 n_cross_ft(c.n_cross_ft[0], c.n_cross_ft[1], c.n_cross_ft[2]);
        pt.torque[i] -= c.arm_i * n_cross_ft;
    }
    pt.force[i] += Vec3(c.force[0], c.force[1], c.force[2]);
}
template <bool kFriction>
[[gnu::always_inline]] inline void add_contact_to_j(const HeldContact& c, Particles& pt) {
    const auto j = static_cast<std::size_t>(c.j);
    if constexpr (kFriction) {
        const Vec3 n_cross_ft(c.n_cross_ft[0], c.n_cross_ft[1], c.n_cross_ft[2]);
        pt.torque[j] -= c.arm_j * n_cross_ft;
    }
    pt.force[j] -= Vec3(c.force[0], c.force[1], c.force[2]);
}

template <bool kFriction, bool kScatter>
void pair_forces_for_rows(ForceKernel kernel, const ContactParams& params, const Mat3& L,
                          const ImageShifts& shifts, const PairList& pairs,
                          std::vector<TangentialSpring>& springs, double dt, const Particles& pt,
                          Particles& pt_out, ForceScratch& scratch, std::size_t row_begin,
                          std::size_t row_end, ForceSums& block_sums) {
    // The compact kernel on several threads takes owner_scatter_forces, never this path.
    if constexpr (kScatter) {
        if (kernel == ForceKernel::compact) {
            if (scratch.potential_energy)
                pair_forces_for_rows_compact<kFriction, Pass2b::scatter, true>(
                    params, L, shifts, pairs, springs, dt, pt, pt_out, scratch, row_begin, row_end,
                    block_sums);
            else
                pair_forces_for_rows_compact<kFriction, Pass2b::scatter, false>(
                    params, L, shifts, pairs, springs, dt, pt, pt_out, scratch, row_begin, row_end,
                    block_sums);
            return;
        }
    }
    pair_forces_for_rows_reference<kFriction, kScatter>(params, L, shifts, pairs, springs, dt, pt,
                                                        pt_out, scratch, row_begin, row_end,
                                                        block_sums);
}

void add_block(ForceSums& total, const ForceSums& block) {
    total.virial += block.virial;
    total.potential_energy += block.potential_energy;
    total.contacts += block.contacts;
    total.sliding += block.sliding;
    if (block.max_overlap_ratio > total.max_overlap_ratio) {
        total.max_overlap_ratio = block.max_overlap_ratio;
        total.max_overlap_i = block.max_overlap_i;
        total.max_overlap_j = block.max_overlap_j;
    }
}

// Blocks [begin, end) of thread t of nt: contiguous, with about n_pairs / nt listed pairs each,
// or the fractions bounds[t] to bounds[t + 1] of them when bounds has nt + 1 entries.
std::pair<std::int64_t, std::int64_t> balanced_block_range(const PairList& pairs, std::size_t n,
                                                           std::size_t block_count, int t, int nt,
                                                           const std::vector<double>* bounds =
                                                               nullptr) {
    const bool use_bounds = bounds && bounds->size() == static_cast<std::size_t>(nt) + 1;
    const auto boundary = [&](int k) -> std::int64_t {
        if (k >= nt)
            return static_cast<std::int64_t>(block_count);
        const double share =
            use_bounds ? (*bounds)[static_cast<std::size_t>(k)] : static_cast<double>(k) / nt;
        const double target = static_cast<double>(pairs.size()) * share;
        std::size_t b = 0;
        while (b < block_count &&
               static_cast<double>(pairs.row_start[std::min(n, b * kRowBlock)]) < target)
            ++b;
        return static_cast<std::int64_t>(b);
    };
    return {boundary(t), boundary(t + 1)};
}

// Marks the particles of [own_begin, own_end) that a pair of an earlier row reaches (the
// first pair where a particle is j, in the transpose, lies before the rows' first pair).
void mark_incoming(const PairList& pairs, std::size_t own_begin, std::size_t own_end,
                   std::vector<std::uint8_t>& incoming) {
    const auto first_own_pair = pairs.row_start[own_begin];
    for (std::size_t m = own_begin; m < own_end; ++m) {
        const auto q = static_cast<std::size_t>(pairs.col_start[m]);
        incoming[m] = q < static_cast<std::size_t>(pairs.col_start[m + 1]) &&
                              pairs.col_pair[q] < first_own_pair
                          ? 1
                          : 0;
    }
}

// Marks the blocks [block_begin, block_end) of a thread whose contacts touch none of its
// incoming particles and no later thread's: they take the one-thread scatter as they are.
void mark_plain_blocks(const PairList& pairs, std::size_t n, std::int64_t block_begin,
                       std::int64_t block_end, std::size_t own_end,
                       const std::vector<std::uint8_t>& incoming,
                       std::vector<std::uint8_t>& plain) {
    for (std::int64_t b = block_begin; b < block_end; ++b) {
        const std::size_t begin = static_cast<std::size_t>(b) * kRowBlock;
        const std::size_t end = std::min(n, begin + kRowBlock);
        bool is_plain = true;
        for (std::size_t i = begin; i < end && is_plain; ++i) {
            is_plain = incoming[i] == 0;
            for (auto p = pairs.row_start[i]; p < pairs.row_start[i + 1] && is_plain; ++p) {
                const auto j = static_cast<std::size_t>(pairs.j[static_cast<std::size_t>(p)]);
                is_plain = j < own_end && incoming[j] == 0;
            }
        }
        plain[static_cast<std::size_t>(b)] = is_plain ? 1 : 0;
    }
}

// Moves the shares of the split halfway toward those that would have equalised the threads'
// busy times (each thread's pairs per second, measured since the last move), and starts a
// new measurement. No move without a measurement of every thread.
void rebalance_split(ForceScratch& scratch, int threads) {
    const auto nt = static_cast<std::size_t>(threads);
    const bool measured = scratch.busy_seconds.size() == nt && scratch.busy_pairs.size() == nt &&
                          scratch.split_bounds.size() == nt + 1;
    if (measured) {
        std::vector<double> rate(nt);
        double rate_sum = 0.0;
        bool usable = true;
        for (std::size_t t = 0; t < nt; ++t) {
            usable = usable && scratch.busy_seconds[t] > 0.0 && scratch.busy_pairs[t] > 0;
            rate[t] = usable ? static_cast<double>(scratch.busy_pairs[t]) / scratch.busy_seconds[t]
                             : 0.0;
            rate_sum += rate[t];
        }
        if (usable && rate_sum > 0.0) {
            std::vector<double> bounds(nt + 1, 0.0);
            for (std::size_t t = 0; t < nt; ++t) {
                const double share = scratch.split_bounds[t + 1] - scratch.split_bounds[t];
                // No thread below a quarter of an equal share: one slow measurement (the
                // host took the core away) must not starve a thread.
                const double moved =
                    std::max(0.25 / threads, share + 0.5 * (rate[t] / rate_sum - share));
                bounds[t + 1] = bounds[t] + moved;
            }
            for (std::size_t t = 1; t < nt; ++t)
                bounds[t] /= bounds[nt];
            bounds[nt] = 1.0;
            scratch.split_bounds = bounds;
        }
    }
    if (scratch.split_bounds.size() != nt + 1) {
        scratch.split_bounds.resize(nt + 1);
        for (std::size_t t = 0; t <= nt; ++t)
            scratch.split_bounds[t] = static_cast<double>(t) / threads;
    }
    scratch.busy_seconds.assign(nt, 0.0);
    scratch.busy_pairs.assign(nt, 0);
}

double seconds_now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// The compact kernel on several threads. Pairs are stored under their smaller index, so the
// contacts of a thread's rows reach only its own particles and those of later threads. Each
// thread computes its blocks (pass 1, 2a, 2b) and adds each contact at once to those of its
// particles that no earlier thread's pair reaches (all of them on the first thread): they get
// every term from its own rows, in contact order. After a barrier it adds to its incoming
// particles first the earlier threads' contacts that reach them (their `outgoing` lists, in
// thread and contact order), then its own contacts that touch them (`deferred`, in contact
// order). So every particle sums the same terms in the same order as the one-thread scatter,
// and nothing is stored per pair or gathered over the untouched pairs.
template <bool kFriction>
void owner_scatter_forces(const ContactParams& params, const Mat3& L, const ImageShifts& shifts,
                          const PairList& pairs, std::vector<TangentialSpring>& springs,
                          double dt, double drag, Particles& pt, ForceScratch& scratch,
                          std::size_t buffer_room) {
    const std::size_t n = pt.size();
    const std::size_t block_count = scratch.block_sums.size();
    const int threads = team_threads();
    scratch.outgoing.resize(static_cast<std::size_t>(threads));
    scratch.deferred.resize(static_cast<std::size_t>(threads));
    // The flags depend only on the list and the split: made again when either changes.
    const bool flags_valid = pairs.generation != 0 &&
                             pairs.generation == scratch.incoming_generation &&
                             scratch.incoming_threads == threads && scratch.incoming.size() == n &&
                             scratch.incoming_bounds == scratch.split_bounds;
    scratch.incoming.resize(n);
    scratch.plain_block.resize(block_count);
    // The split moves only with the flags, which it decides.
    if (!flags_valid) {
        if (scratch.balance_by_time)
            rebalance_split(scratch, threads);
        else if (scratch.split_bounds.size() != static_cast<std::size_t>(threads) + 1)
            scratch.split_bounds.clear(); // equal shares
    }
    int used_threads = threads;
    run_team(threads, [&](int t, int thread_count) {
        const double started = scratch.balance_by_time ? seconds_now() : 0.0;
        const auto [block_begin, block_end] = balanced_block_range(
            pairs, n, block_count, t, thread_count, &scratch.split_bounds);
        const std::size_t own_begin = std::min(n, static_cast<std::size_t>(block_begin) * kRowBlock);
        const std::size_t own_end = std::min(n, static_cast<std::size_t>(block_end) * kRowBlock);
        if (t == 0)
            used_threads = thread_count;
        // A thread reads and writes only its own particles' flags.
        if (!flags_valid || thread_count != threads) {
            mark_incoming(pairs, own_begin, own_end, scratch.incoming);
            mark_plain_blocks(pairs, n, block_begin, block_end, own_end, scratch.incoming,
                              scratch.plain_block);
        }
        const std::uint8_t* const incoming = scratch.incoming.data();
        for (std::size_t i = own_begin; i < own_end; ++i) {
            pt.force[i].setZero();
            pt.torque[i].setZero();
        }
        const std::size_t buffer_begin = static_cast<std::size_t>(t) * buffer_room;
        auto& outgoing = scratch.outgoing[static_cast<std::size_t>(t)];
        auto& deferred = scratch.deferred[static_cast<std::size_t>(t)];
        outgoing.clear();
        deferred.clear();
        for (std::int64_t b = block_begin; b < block_end; ++b) {
            const auto begin = static_cast<std::size_t>(b) * kRowBlock;
            auto& sums = scratch.block_sums[static_cast<std::size_t>(b)];
            const std::size_t end = std::min(n, begin + kRowBlock);
            if (scratch.plain_block[static_cast<std::size_t>(b)] != 0) {
                if (scratch.potential_energy)
                    pair_forces_for_rows_compact<kFriction, Pass2b::scatter, true>(
                        params, L, shifts, pairs, springs, dt, pt, pt, scratch, begin, end, sums,
                        buffer_begin);
                else
                    pair_forces_for_rows_compact<kFriction, Pass2b::scatter, false>(
                        params, L, shifts, pairs, springs, dt, pt, pt, scratch, begin, end, sums,
                        buffer_begin);
            } else if (scratch.potential_energy)
                pair_forces_for_rows_compact<kFriction, Pass2b::owned, true>(
                    params, L, shifts, pairs, springs, dt, pt, pt, scratch, begin, end, sums,
                    buffer_begin, own_end, &outgoing, &deferred, incoming);
            else
                pair_forces_for_rows_compact<kFriction, Pass2b::owned, false>(
                    params, L, shifts, pairs, springs, dt, pt, pt, scratch, begin, end, sums,
                    buffer_begin, own_end, &outgoing, &deferred, incoming);
        }
        const double computed = scratch.balance_by_time ? seconds_now() : 0.0;
        team_barrier();
        const double released = scratch.balance_by_time ? seconds_now() : 0.0;
        for (int earlier = 0; earlier < t; ++earlier)
            for (const HeldContact& c : scratch.outgoing[static_cast<std::size_t>(earlier)]) {
                const auto j = static_cast<std::size_t>(c.j);
                if (j >= own_begin && j < own_end)
                    add_contact_to_j<kFriction>(c, pt);
            }
        for (const HeldContact& c : deferred) {
            if (incoming[c.i])
                add_contact_to_i<kFriction>(c, pt);
            const auto j = static_cast<std::size_t>(c.j);
            if (j < own_end && incoming[j])
                add_contact_to_j<kFriction>(c, pt);
        }
        if (drag != 0.0)
            for (std::size_t i = own_begin; i < own_end; ++i)
                pt.force[i] -= drag * pt.u[i];
        const auto tt = static_cast<std::size_t>(t);
        if (scratch.balance_by_time && thread_count == threads &&
            tt < scratch.busy_seconds.size() && tt < scratch.busy_pairs.size()) {
            scratch.busy_seconds[tt] += (computed - started) + (seconds_now() - released);
            scratch.busy_pairs[tt] += pairs.row_start[own_end] - pairs.row_start[own_begin];
        }
    });
    scratch.incoming_generation = pairs.generation;
    scratch.incoming_threads = used_threads;
    scratch.incoming_bounds = scratch.split_bounds;
}

} // namespace

ForceSums compute_forces(const ContactParams& params, const Cell& cell, const PairList& pairs,
                         std::vector<TangentialSpring>& springs, double dt, double drag,
                         Particles& pt, ForceScratch& scratch) {
    const bool friction = params.frictional();
    const std::size_t n = pt.size();
    const std::size_t n_pairs = pairs.size();
    if (friction)
        springs.resize(n_pairs);
    const std::size_t block_count = (n + kRowBlock - 1) / kRowBlock;
    scratch.block_sums.assign(block_count, ForceSums{});
    const ImageShifts shifts(cell.h());
    const Mat3& L = cell.velocity_gradient();
    const bool parallel =
        static_cast<std::int64_t>(n) >= kMinParallelItems && team_threads() > 1;
    // The compact kernel's room per thread: the most listed pairs of one block, rounded up to
    // whole cache lines of doubles so that two threads' rooms share no line.
    std::size_t buffer_room = 0;
    if (scratch.kernel == ForceKernel::compact) {
        for (std::size_t b = 0; b < block_count; ++b)
            buffer_room = std::max(
                buffer_room,
                static_cast<std::size_t>(pairs.row_start[std::min(n, (b + 1) * kRowBlock)] -
                                         pairs.row_start[b * kRowBlock]));
        buffer_room = (buffer_room + 7) / 8 * 8;
        const std::size_t room = buffer_room * static_cast<std::size_t>(parallel ? team_threads() : 1);
        scratch.touch_pair.resize(room);
        scratch.touch_row.resize(room);
        scratch.touch_r.resize(room);
        scratch.touch_r_sq.resize(room);
        scratch.touch_force.resize(3 * room);
        scratch.touch_torque.resize(3 * room);
        scratch.touch_arm.resize(2 * room);
        scratch.touch_energy.resize(room);
        scratch.touch_ratio.resize(room);
        scratch.touch_sliding.resize(room);
        if (friction)
            scratch.touch_spring.resize(3 * room);
    }

    if (parallel && scratch.kernel == ForceKernel::compact) {
        if (friction)
            owner_scatter_forces<true>(params, L, shifts, pairs, springs, dt, drag, pt, scratch,
                                       buffer_room);
        else
            owner_scatter_forces<false>(params, L, shifts, pairs, springs, dt, drag, pt, scratch,
                                        buffer_room);
    } else if (!parallel) {
        for (std::size_t i = 0; i < n; ++i) {
            pt.force[i].setZero();
            pt.torque[i].setZero();
        }
        for (std::size_t b = 0; b < block_count; ++b) {
            const std::size_t begin = b * kRowBlock;
            const std::size_t end = std::min(n, begin + kRowBlock);
            if (friction)
                pair_forces_for_rows<true, true>(scratch.kernel, params, L, shifts, pairs, springs, dt, pt, pt,
                                                 scratch, begin, end, scratch.block_sums[b]);
            else
                pair_forces_for_rows<false, true>(scratch.kernel, params, L, shifts, pairs, springs, dt, pt, pt,
                                                  scratch, begin, end, scratch.block_sums[b]);
        }
        if (drag != 0.0)
            for (std::size_t i = 0; i < n; ++i)
                pt.force[i] -= drag * pt.u[i];
    } else {
        // Several threads, the reference kernel: every listed pair's force stored (zero when
        // not touching), then gathered per particle.
        scratch.pair_force.resize(n_pairs, Vec3::Zero());
        if (friction) {
            scratch.pair_torque_i.resize(n_pairs, Vec3::Zero());
            scratch.pair_torque_j.resize(n_pairs, Vec3::Zero());
        }
        run_team(team_threads(), [&](int thread, int thread_count) {
            // Each thread takes a contiguous range of blocks holding an equal share of the
            // pairs, not of the rows: pairs are stored with their lower index, and in the
            // spatial order the first rows own the pairs across the periodic boundary, so equal
            // row halves are unequal work (measured: one of two threads idle about 1/6 of the
            // time). Contiguous, because the gather below reads these results mostly on the
            // same core (interleaved blocks, schedule(dynamic), were 35% slower). Each block's
            // results and the order of their reduction do not depend on who computes them.
            const auto [block_begin, block_end] =
                balanced_block_range(pairs, n, block_count, thread, thread_count);
            for (std::int64_t b = block_begin; b < block_end; ++b) {
                const auto begin = static_cast<std::size_t>(b) * kRowBlock;
                const auto end = std::min(n, begin + kRowBlock);
                auto& sums = scratch.block_sums[static_cast<std::size_t>(b)];
                if (friction)
                    pair_forces_for_rows<true, false>(scratch.kernel, params, L, shifts, pairs, springs, dt, pt, pt,
                                                      scratch, begin, end, sums);
                else
                    pair_forces_for_rows<false, false>(scratch.kernel, params, L, shifts, pairs, springs, dt, pt,
                                                       pt, scratch, begin, end, sums);
            }
            team_barrier(); // every pair result is stored before any particle gathers
            // Gather in the scatter's order: first the pairs where i is j (by pair index), then
            // i's own row. Each particle gets the same sum, bit for bit, as on one thread.
            const auto [gather_begin, gather_end] =
                team_block(static_cast<std::int64_t>(n), thread, thread_count);
            for (auto i = static_cast<std::size_t>(gather_begin);
                 i < static_cast<std::size_t>(gather_end); ++i) {
                Vec3 f = Vec3::Zero();
                Vec3 t = Vec3::Zero();
                for (auto q = pairs.col_start[i]; q < pairs.col_start[i + 1]; ++q) {
                    const auto p =
                        static_cast<std::size_t>(pairs.col_pair[static_cast<std::size_t>(q)]);
                    f -= scratch.pair_force[p];
                    if (friction)
                        t += scratch.pair_torque_j[p];
                }
                for (auto p = pairs.row_start[i]; p < pairs.row_start[i + 1]; ++p) {
                    f += scratch.pair_force[static_cast<std::size_t>(p)];
                    if (friction)
                        t += scratch.pair_torque_i[static_cast<std::size_t>(p)];
                }
                if (drag != 0.0)
                    f -= drag * pt.u[i];
                pt.force[i] = f;
                pt.torque[i] = t;
            }
        });
    }

    ForceSums total;
    for (const auto& block : scratch.block_sums)
        add_block(total, block);
    return total;
}

std::vector<TangentialSpring> carry_springs(const PairList& old_pairs,
                                            const std::vector<TangentialSpring>& old_springs,
                                            const PairList& new_pairs,
                                            const std::vector<std::int32_t>& new_to_old) {
    std::vector<TangentialSpring> springs(new_pairs.size());
    if (old_springs.empty() || old_pairs.particle_count() != new_pairs.particle_count())
        return springs;
    const bool renumbered = !new_to_old.empty();
    const auto n = static_cast<std::int64_t>(new_pairs.particle_count());
    for_blocks(n, [&](std::int64_t begin, std::int64_t end) {
        for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
            for (auto p = static_cast<std::size_t>(new_pairs.row_start[i]);
                 p < static_cast<std::size_t>(new_pairs.row_start[i + 1]); ++p) {
                std::int32_t a = static_cast<std::int32_t>(i);
                std::int32_t b = new_pairs.j[p];
                if (renumbered) {
                    a = new_to_old[static_cast<std::size_t>(a)];
                    b = new_to_old[static_cast<std::size_t>(b)];
                }
                // The old list holds the pair under its smaller index; the spring of (j, i) is
                // minus the spring of (i, j).
                const double sign = a < b ? 1.0 : -1.0;
                const std::int64_t q = a < b ? old_pairs.find(a, b) : old_pairs.find(b, a);
                if (q >= 0)
                    springs[p].xi = sign * old_springs[static_cast<std::size_t>(q)].xi;
            }
        }
    });
    return springs;
}

} // namespace flowarrest::sim

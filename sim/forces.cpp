#include "sim/forces.hpp"

#include "sim/parallel.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace flowarrest::sim {

namespace {

// Rows per reduction block: fixed, so that sums do not depend on the thread count.
constexpr std::size_t kRowBlock = 64;

// kScatter: add each pair force to both particles at once (one thread). Otherwise store it
// per pair for the gather pass. Both orders of summation are the same (see gather below).
template <bool kFriction, bool kScatter>
void pair_forces_for_rows(const ContactParams& params_in, const Mat3& L_in,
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
                g.v_ij += L * r_ij;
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
        static_cast<std::int64_t>(n) >= kMinParallelItems && omp_get_max_threads() > 1;

    if (!parallel) {
        for (std::size_t i = 0; i < n; ++i) {
            pt.force[i].setZero();
            pt.torque[i].setZero();
        }
        for (std::size_t b = 0; b < block_count; ++b) {
            const std::size_t begin = b * kRowBlock;
            const std::size_t end = std::min(n, begin + kRowBlock);
            if (friction)
                pair_forces_for_rows<true, true>(params, L, shifts, pairs, springs, dt, pt, pt,
                                                 scratch, begin, end, scratch.block_sums[b]);
            else
                pair_forces_for_rows<false, true>(params, L, shifts, pairs, springs, dt, pt, pt,
                                                  scratch, begin, end, scratch.block_sums[b]);
        }
        if (drag != 0.0)
            for (std::size_t i = 0; i < n; ++i)
                pt.force[i] -= drag * pt.u[i];
    } else {
        scratch.pair_force.resize(n_pairs);
        if (friction) {
            scratch.pair_torque_i.resize(n_pairs);
            scratch.pair_torque_j.resize(n_pairs);
        }
#pragma omp parallel
        {
#pragma omp for schedule(static)
            for (std::int64_t b = 0; b < static_cast<std::int64_t>(block_count); ++b) {
                const auto begin = static_cast<std::size_t>(b) * kRowBlock;
                const auto end = std::min(n, begin + kRowBlock);
                auto& sums = scratch.block_sums[static_cast<std::size_t>(b)];
                if (friction)
                    pair_forces_for_rows<true, false>(params, L, shifts, pairs, springs, dt, pt, pt,
                                                      scratch, begin, end, sums);
                else
                    pair_forces_for_rows<false, false>(params, L, shifts, pairs, springs, dt, pt,
                                                       pt, scratch, begin, end, sums);
            }
            // Gather in the scatter's order: first the pairs where i is j (by pair index), then
            // i's own row. Each particle gets the same sum, bit for bit, as on one thread.
#pragma omp for schedule(static)
            for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(n); ++ii) {
                const auto i = static_cast<std::size_t>(ii);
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
        }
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
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
    for (std::int64_t ii = 0; ii < n; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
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
    return springs;
}

} // namespace flowarrest::sim

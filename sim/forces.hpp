#pragma once
// forces: the one loop that joins pairs, geometry, contact model and history. It returns the
// contact virial and contact statistics.
//
// Determinism: pair forces are computed independently, then each particle gathers its pairs
// in list order, and sums over pairs are reduced in fixed blocks of rows. The result is
// therefore bit-identical for any number of OpenMP threads.
#include "sim/cell.hpp"
#include "sim/contact_model.hpp"
#include "sim/neighbor_list.hpp"
#include "sim/particles.hpp"

#include <cstdint>
#include <vector>

namespace flowarrest::sim {

struct ForceSums {
    Mat3 virial =
        Mat3::Zero(); // sum over contacts of r_ij (x) F_ij (F_ij: force on i), unsymmetrised
    double potential_energy = 0;  // sum of k_n delta^2 / 2 + k_t |xi|^2 / 2
    long contacts = 0;            // pairs with delta > 0
    long sliding = 0;             // contacts at the Coulomb cap
    double max_overlap_ratio = 0; // largest delta / (R_i + R_j)
    int max_overlap_i = -1, max_overlap_j = -1;
};

// compact (default): a branch-free distance pass over the listed pairs keeps the touching
// ones, then the contact forces over that list. reference: one pass with a branch per pair
// (the kernel before issue 11, kept as the tests' reference). Both give the same bits.
enum class ForceKernel { compact, reference };

// A contact whose force waits for the barrier of the several-thread scatter: its particles
// and what pass 2b adds to them (n x F_t and the arms: zero without friction).
struct HeldContact {
    std::int32_t i, j;
    double force[3];
    double n_cross_ft[3];
    double arm_i, arm_j;
};

// Per-pair results and per-block sums, kept between calls to avoid reallocation.
struct ForceScratch {
    ForceKernel kernel = ForceKernel::compact;
    // Sum the contacts' elastic energy into ForceSums::potential_energy (the compact kernel;
    // off, it stays 0 and the kernel skips it: 2.7% of a step at N = 1e4).
    bool potential_energy = true;
    // The compact kernel's list of touching pairs: pair index, its row i, r_ij, |r_ij|^2.
    // These and the per-contact results hold one block per thread, reused block after block.
    std::vector<std::int32_t> touch_pair, touch_row;
    std::vector<Vec3> touch_r;
    std::vector<double> touch_r_sq;
    // Its per-contact results: force, n x F_t (3 each), arms (2), energy, overlap ratio.
    std::vector<double> touch_force, touch_torque, touch_arm, touch_energy, touch_ratio;
    std::vector<double> touch_spring; // the advanced spring, 3 per contact
    std::vector<std::int32_t> touch_sliding;
    std::vector<Vec3> pair_force;
    std::vector<Vec3> pair_torque_i; // torque on i from this pair
    std::vector<Vec3> pair_torque_j; // torque on j from this pair
    std::vector<ForceSums> block_sums;
    // The compact kernel on several threads: per thread the contacts whose j belongs to a
    // later thread's rows (`outgoing`) and those that wait for the barrier because they touch
    // an incoming particle (`deferred`); per particle whether an earlier thread's pairs reach
    // it (`incoming`) and per block whether its contacts reach only the thread's own
    // non-incoming particles (`plain_block`), made once per pair list, thread count and split
    // (the three `incoming_*` fields).
    std::vector<std::vector<HeldContact>> outgoing, deferred;
    std::vector<std::uint8_t> incoming;
    std::vector<std::uint8_t> plain_block;
    std::uint64_t incoming_generation = 0;
    int incoming_threads = 0;
    std::vector<double> incoming_bounds;
    // The compact kernel's split on several threads: thread t takes the row blocks holding
    // the listed pairs from fraction split_bounds[t] to split_bounds[t + 1] (empty: equal
    // shares). With balance_by_time, at each new pair list the shares move halfway toward
    // those that would have equalised the threads' busy times since the last move (LAMMPS'
    // balancing by time): on this VM the thread whose pairs reach the other core's particles
    // ran up to 1.2x longer when the two vCPUs sat far apart. Any split gives the same bits.
    bool balance_by_time = true;
    std::vector<double> split_bounds;
    std::vector<double> busy_seconds;     // per thread, since the split last moved
    std::vector<std::int64_t> busy_pairs; // listed pairs walked per thread, same window
};

// Contact forces and torques on every particle from x, u, omega and the cell's L.
// springs is parallel to pairs (ignored, and may be empty, for a frictionless model) and is
// advanced by one step of dt. drag adds a viscous force -drag u to every particle
// (LAMMPS fix viscous), 0 for none.
ForceSums compute_forces(const ContactParams& params, const Cell& cell, const PairList& pairs,
                         std::vector<TangentialSpring>& springs, double dt, double drag,
                         Particles& particles, ForceScratch& scratch);

// Springs for a new pair list, carried over from the old one by the unordered pair (i, j)
// (as LAMMPS fix NEIGH_HISTORY); new pairs start with a zero spring. When the particles were
// renumbered between the lists, new_to_old[k] is the old index of new particle k (empty: no
// renumbering).
std::vector<TangentialSpring> carry_springs(const PairList& old_pairs,
                                            const std::vector<TangentialSpring>& old_springs,
                                            const PairList& new_pairs,
                                            const std::vector<std::int32_t>& new_to_old = {});

} // namespace flowarrest::sim

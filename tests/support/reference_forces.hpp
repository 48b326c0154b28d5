#pragma once
// Brute-force reference for the force loop: every pair against every periodic image within
// a range, with fresh (zero) tangential springs. O(N^2 (2K+1)^3); small systems only.
#include "sim/cell.hpp"
#include "sim/contact_model.hpp"
#include "sim/particles.hpp"

#include <set>
#include <utility>
#include <vector>

namespace flowarrest::testing {

struct ReferenceForces {
    std::vector<sim::Vec3> force, torque;
    sim::Mat3 virial = sim::Mat3::Zero();
    std::set<std::pair<int, int>> contacts; // (i, j) with i < j
};

// Positions from p.s in the given (unreduced) cell; images n with |n_k| <= image_range.
ReferenceForces reference_forces(const sim::ContactParams& params, const sim::Cell& cell,
                                 const sim::Particles& p, double dt, int image_range);

} // namespace flowarrest::testing

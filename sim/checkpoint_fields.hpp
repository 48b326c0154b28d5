#pragma once
// checkpoint_fields: the stored fields of a RunCheckpoint (the simulation state, the cell's
// reference, the detector and the run's progress), listed once. The run file's /checkpoint
// writer and reader (sim/checkpoint_io.cpp) are loops over this list, and the round-trip test
// (tests/physics/checkpoint_test.cpp) walks it too, so a new state field is added here only.
#include "sim/arrest_run.hpp"
#include "sim/run_config_fields.hpp"

namespace flowarrest::sim {

// Calls visit(name, member, stored) for every field; member is a (const) reference to a
// double, long, int, bool, Mat3, std::vector of Vec3 / double / std::int32_t / std::uint8_t /
// TangentialSpring / RunSample, or the (t, mu) deque. Names are the dataset or attribute
// names in /checkpoint, frozen: old files are read by them.
template <class Checkpoint, class Visitor>
void visit_checkpoint_fields(Checkpoint& cp, Visitor&& visit) {
    const Stored a = Stored::always, o = Stored::optional;
    auto& st = cp.simulation;
    auto& p = st.particles;
    visit("s", p.s, a);
    visit("x", p.x, a);
    visit("u", p.u, a);
    visit("omega", p.omega, a);
    visit("force", p.force, a);
    visit("torque", p.torque, a);
    visit("radius", p.radius, a);
    visit("mass", p.mass, a);
    visit("inv_mass", p.inv_mass, a);
    visit("inv_inertia", p.inv_inertia, a);
    visit("ids", st.ids, a);
    visit("h", st.h, a);
    visit("L", st.L, a);
    auto& nb = st.neighbors;
    visit("row_start", nb.pairs.row_start, a);
    visit("pair_j", nb.pairs.j, a);
    visit("pair_image", nb.pairs.image, a);
    visit("col_start", nb.pairs.col_start, a);
    visit("col_pair", nb.pairs.col_pair, a);
    // Not nb.pairs.generation: it names a list within one process (NeighborList::restore
    // gives the restored list a new one), so it is not state.
    visit("s_at_build", nb.s_at_build, a);
    visit("h_at_build", nb.h_at_build, a);
    visit("h_inv_at_build", nb.h_inv_at_build, a);
    visit("r_list", nb.r_list, a);
    visit("springs", st.springs, a);
    visit("virial", st.sums.virial, a);
    visit("potential_energy", st.sums.potential_energy, a);
    visit("contacts", st.sums.contacts, a);
    visit("sliding", st.sums.sliding, a);
    visit("max_overlap_ratio", st.sums.max_overlap_ratio, a);
    visit("max_overlap_i", st.sums.max_overlap_i, a);
    visit("max_overlap_j", st.sums.max_overlap_j, a);
    visit("step", st.step, a);
    visit("rebuilds", st.rebuilds, a);
    visit("reductions", st.reductions, a);
    visit("last_sort_step", st.last_sort_step, a);
    visit("reference_cell", cp.reference_cell, a);
    visit("half_kicks", cp.half_kicks, a);
    // Absent before the volume quench existed (then off: nothing left to quench, 0).
    visit("quench_remaining", cp.quench_remaining, o);
    visit("detector_mobile", cp.detector.mobile, a);
    visit("detector_t_c", cp.detector.t_c, a);
    visit("detector_t_sustained", cp.detector.t_sustained, a);
    visit("detector_below_since", cp.detector.below_since, a);
    auto& pr = cp.progress;
    visit("samples", pr.samples, a);
    visit("mu_history", pr.mu_history, a);
    visit("sample_index", pr.sample_index, a);
    visit("finished", pr.finished, a);
    visit("runaway", pr.runaway, a);
    visit("wall_seconds", pr.wall_seconds, a);
    visit("mu_at_arrest", pr.mu_at_arrest, a);
    visit("mu_window_used", pr.mu_window_used, a);
}

} // namespace flowarrest::sim

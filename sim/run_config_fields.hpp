#pragma once
// run_config_fields: the stored fields of a RunConfig, listed once. The run file's
// checkpoint config/ (written and read back), its /parameters and simulate's parameter line
// (cli::parameter_list) all walk this list, so a new field is added here and nowhere else
// (apart from its option in apps/simulate_options.cpp, which carries the help text).
#include "sim/arrest_run.hpp"

#include <cstdint>
#include <optional>
#include <string_view>

namespace flowarrest::sim {

// `always`: in every run file this version reads. `optional`: absent from run files written
// before the field existed; read_config then keeps what those runs used (see there).
enum class Stored { always, optional };

// Calls visit(name, member, stored) for every field, in the order of the parameter line;
// member is a (const) reference to a double, long, std::uint64_t, std::string or one of the
// enums below.
template <class Config, class Visitor> void visit_config_fields(Config& c, Visitor&& visit) {
    auto& ct = c.sim.contact;
    const Stored a = Stored::always, o = Stored::optional;
    visit("n", c.n, a);
    visit("width", c.width, a);
    visit("phi0", c.phi0, a);
    visit("seed", c.seed, a);
    visit("mu_s", ct.mu_s, a);
    visit("k_n", ct.k_n, a);
    visit("k_t", ct.k_t, a);
    visit("gamma_n", ct.gamma_n, a);
    visit("gamma_t", ct.gamma_t, a);
    visit("torque_arm", ct.torque_arm, a);
    visit("dt", c.sim.dt, a);
    visit("skin", c.sim.skin, a);
    visit("inner_skin", c.sim.inner_skin, o); // cost only: a run is the same bits without it
    visit("sort_interval", c.sim.sort_interval, a);
    visit("drag", c.sim.drag, a);
    visit("finite_check_interval", c.sim.finite_check_interval, a);
    visit("max_overlap_ratio", c.sim.max_overlap_ratio, a);
    visit("p_a", c.p_a, a);
    visit("tau_a", c.tau_a, a);
    visit("cell_mass_factor", c.cell_mass_factor, a);
    visit("mass_reference_n", c.mass_reference_n, o);
    visit("cell_damping", c.cell_damping, a);
    visit("reference", c.reference, a);
    visit("reference_reset_interval", c.reference_reset_interval, a);
    visit("control", c.control, o);
    visit("volume_mass_factor", c.volume_mass_factor, o);
    visit("volume_damping", c.volume_damping, o);
    visit("volume_quench", c.volume_quench, o);
    visit("volume_quench_count", c.volume_quench_count, o);
    visit("t_max", c.t_max, a);
    visit("hold_time", c.hold_time, a);
    visit("runaway_width_factor", c.runaway_width_factor, o);
    visit("runaway_stretch", c.runaway_stretch, o);
    visit("gamma_dot_min", c.arrest.gamma_dot_min, a);
    visit("mobile_gamma_dot", c.arrest.mobile_gamma_dot, a);
    visit("mobile_phi", c.arrest.mobile_phi, a);
    visit("sustain_time", c.arrest.sustain_time, a);
    visit("arrest_rate", c.arrest.rate, o);
    visit("arrest_criterion", c.arrest.criterion, o);
    visit("mu_window", c.mu_window, a);
    visit("mu_every", c.mu_every, a);
    visit("sampling", c.sampling, a);
    visit("samples_per_decade", c.samples_per_decade, a);
    visit("sample_interval", c.sample_interval, a);
    visit("preset", c.preset, o);
}

// Every value of each stored enum. The order is frozen: the oldest run files hold some enums
// as ordinals of this order (torque_arm, reference, sampling), so reordering an enum's
// declaration changes nothing here, and a new value goes at the end.
template <class E> struct EnumValues;
template <> struct EnumValues<TorqueArm> {
    static constexpr TorqueArm all[] = {TorqueArm::radius, TorqueArm::contact_point};
};
template <> struct EnumValues<ReferencePolicy> {
    static constexpr ReferencePolicy all[] = {ReferencePolicy::flip_consistent,
                                              ReferencePolicy::fixed, ReferencePolicy::reset_every,
                                              ReferencePolicy::current};
};
template <> struct EnumValues<ControlMode> {
    static constexpr ControlMode all[] = {ControlMode::pk2, ControlMode::cauchy,
                                          ControlMode::mixed};
};
template <> struct EnumValues<VolumeQuench> {
    static constexpr VolumeQuench all[] = {VolumeQuench::off, VolumeQuench::first,
                                           VolumeQuench::always};
};
template <> struct EnumValues<ArrestRate> {
    static constexpr ArrestRate all[] = {ArrestRate::deviatoric, ArrestRate::full};
};
template <> struct EnumValues<ArrestCriterion> {
    static constexpr ArrestCriterion all[] = {ArrestCriterion::first_crossing,
                                              ArrestCriterion::sustained};
};
template <> struct EnumValues<Sampling> {
    static constexpr Sampling all[] = {Sampling::logarithmic, Sampling::linear};
};

// The value whose to_string is `text`, if any.
template <class E> std::optional<E> enum_from_name(std::string_view text) {
    for (E e : EnumValues<E>::all)
        if (text == to_string(e))
            return e;
    return std::nullopt;
}

} // namespace flowarrest::sim

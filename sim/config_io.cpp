#include "sim/config_io.hpp"

#include "sim/hdf5_support.hpp"
#include "sim/run_config_fields.hpp"

#include <type_traits>

namespace flowarrest::sim {

namespace {

// An enum attribute: written by name; the oldest run files hold some as the ordinal of
// EnumValues' frozen order (sim/run_config_fields.hpp).
template <class E> E get_enum(const H5::Group& g, const std::string& name, const std::string& what) {
    if (!g.attrExists(name))
        throw InputError(what + " has no attribute " + name);
    if (hdf5::is_string(g, name)) {
        const std::string text = hdf5::get_s(g, name, what);
        if (const auto e = enum_from_name<E>(text))
            return *e;
        throw InputError(what + " " + name + " '" + text + "' is unknown");
    }
    const long k = hdf5::get_l(g, name, what);
    const auto& all = EnumValues<E>::all;
    if (k < 0 || k >= static_cast<long>(std::size(all)))
        throw InputError(what + " " + name + " " + std::to_string(k) + " is invalid");
    return all[k];
}

} // namespace

void write_config(H5::Group& g, const RunConfig& c) {
    visit_config_fields(c, [&](const char* name, const auto& v, Stored) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
            hdf5::put_d(g, name, v);
        else if constexpr (std::is_same_v<T, std::string>)
            hdf5::put_s(g, name, v);
        else if constexpr (std::is_enum_v<T>)
            hdf5::put_s(g, name, to_string(v)); // by name: an ordinal would change with the enum
        else
            hdf5::put_l(g, name, static_cast<long>(v));
    });
}

RunConfig read_config(const H5::Group& g, const std::string& path) {
    const std::string what = path + ": checkpoint";
    RunConfig c;
    visit_config_fields(c, [&](const char* name, auto& v, Stored stored) {
        if (stored == Stored::optional && !g.attrExists(name))
            return;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
            v = hdf5::get_d(g, name, what);
        else if constexpr (std::is_same_v<T, std::string>)
            v = hdf5::get_s(g, name, what);
        else if constexpr (std::is_enum_v<T>)
            v = get_enum<T>(g, name, what);
        else
            v = static_cast<T>(hdf5::get_l(g, name, what));
    });
    // What the optional fields meant in the run files written before them.
    if (!g.attrExists("control")) {
        // Before the control modes: the PK2 control, one mass for the whole cell, no volume
        // drag or quench.
        c.control = ControlMode::pk2;
        c.volume_mass_factor = c.cell_mass_factor;
        c.volume_damping = 0.0;
        c.volume_quench = VolumeQuench::off;
    } else {
        for (const char* name : {"volume_mass_factor", "volume_damping", "volume_quench"})
            if (!g.attrExists(name))
                throw InputError(path + ": checkpoint has no attribute " + name);
        if (!g.attrExists("volume_quench_count"))
            c.volume_quench_count = 1; // the first version quenched once
    }
    if (!g.attrExists("mass_reference_n"))
        c.mass_reference_n = 0; // masses from the run's own N
    if (g.attrExists("arrest_rate") != g.attrExists("arrest_criterion"))
        throw InputError(path + ": checkpoint has one of arrest_rate and arrest_criterion");
    if (!g.attrExists("arrest_rate")) { // the PRL's deviatoric rate and first crossing
        c.arrest.rate = ArrestRate::deviatoric;
        c.arrest.criterion = ArrestCriterion::first_crossing;
    }
    // runaway_width_factor, runaway_stretch: absent before the runaway criteria; the defaults.
    return c;
}

} // namespace flowarrest::sim

#include "sim/checkpoint_io.hpp"

#include "sim/checkpoint_fields.hpp"
#include "sim/config_io.hpp"
#include "sim/hdf5_support.hpp"
#include "sim/trajectory_io.hpp"

#include <type_traits>

namespace flowarrest::sim {

namespace {

using hdf5::get;
using hdf5::put;

// A RunSample as one row: the 12 scalars, then h, the Cauchy and the PK2 stress row-major.
constexpr std::size_t kSampleScalars = 12, kSampleWidth = kSampleScalars + 27;
template <class Sample, class F> void visit_sample_scalars(Sample& s, F&& f) {
    for (auto* v : {&s.t, &s.gamma_dot, &s.volumetric_rate, &s.gamma_dot_full, &s.phi, &s.p,
                    &s.tau, &s.mu, &s.Z, &s.sliding_fraction, &s.ke_translational,
                    &s.ke_rotational})
        f(*v);
}
void sample_into(const RunSample& s, double* out) {
    visit_sample_scalars(s, [&](double v) { *out++ = v; });
    hdf5::matrix_into(s.h, out);
    hdf5::matrix_into(s.cauchy, out + 9);
    hdf5::matrix_into(s.pk2, out + 18);
}
RunSample sample_from(const double* in) {
    RunSample s;
    visit_sample_scalars(s, [&](double& v) { v = *in++; });
    s.h = hdf5::matrix_from(in);
    s.cauchy = hdf5::matrix_from(in + 9);
    s.pk2 = hdf5::matrix_from(in + 18);
    return s;
}

template <class T> constexpr bool is_raw_array_v = false;
template <> constexpr bool is_raw_array_v<std::vector<double>> = true;
template <> constexpr bool is_raw_array_v<std::vector<std::int32_t>> = true;
template <> constexpr bool is_raw_array_v<std::vector<std::uint8_t>> = true;

// Vectors of Vec3 and springs as [n][3], matrices as [3][3], samples as [n][kSampleWidth],
// the (t, mu) history as [n][2]; scalars as attributes.
template <class T> void write_field(H5::Group& g, const std::string& name, const T& v) {
    if constexpr (std::is_same_v<T, std::vector<Vec3>> ||
                  std::is_same_v<T, std::vector<TangentialSpring>>) {
        std::vector<double> flat;
        flat.reserve(3 * v.size());
        for (const auto& e : v) {
            const Vec3& x = [&]() -> const Vec3& {
                if constexpr (std::is_same_v<T, std::vector<Vec3>>)
                    return e;
                else
                    return e.xi;
            }();
            flat.insert(flat.end(), {x[0], x[1], x[2]});
        }
        put(g, name, flat.data(), v.size(), 3);
    } else if constexpr (is_raw_array_v<T>) {
        put(g, name, v.data(), v.size(), 1);
    } else if constexpr (std::is_same_v<T, Mat3>) {
        double flat[9];
        hdf5::matrix_into(v, flat);
        put(g, name, flat, 3, 3);
    } else if constexpr (std::is_same_v<T, std::vector<RunSample>>) {
        std::vector<double> flat(v.size() * kSampleWidth);
        for (std::size_t k = 0; k < v.size(); ++k)
            sample_into(v[k], flat.data() + k * kSampleWidth);
        put(g, name, flat.data(), v.size(), kSampleWidth);
    } else if constexpr (std::is_same_v<T, std::deque<std::pair<double, double>>>) {
        std::vector<double> flat;
        for (const auto& [t, mu] : v)
            flat.insert(flat.end(), {t, mu});
        put(g, name, flat.data(), v.size(), 2);
    } else if constexpr (std::is_same_v<T, double>) {
        hdf5::put_d(g, name, v);
    } else if constexpr (std::is_same_v<T, bool>) {
        hdf5::put_l(g, name, v ? 1 : 0);
    } else {
        static_assert(std::is_integral_v<T>, "a checkpoint field of a type not written here");
        hdf5::put_l(g, name, static_cast<long>(v));
    }
}

template <class T>
void read_field(const H5::Group& g, const std::string& name, T& v, const std::string& what) {
    if constexpr (std::is_same_v<T, std::vector<Vec3>> ||
                  std::is_same_v<T, std::vector<TangentialSpring>>) {
        const auto flat = get<double>(g, name, 3, what);
        v.resize(flat.size() / 3);
        for (std::size_t i = 0; i < v.size(); ++i) {
            const Vec3 x(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
            if constexpr (std::is_same_v<T, std::vector<Vec3>>)
                v[i] = x;
            else
                v[i].xi = x;
        }
    } else if constexpr (is_raw_array_v<T>) {
        v = get<typename T::value_type>(g, name, 1, what);
    } else if constexpr (std::is_same_v<T, Mat3>) {
        const auto flat = get<double>(g, name, 3, what);
        if (flat.size() != 9)
            throw InputError(what + " " + name + " is not 3x3");
        v = hdf5::matrix_from(flat.data());
    } else if constexpr (std::is_same_v<T, std::vector<RunSample>>) {
        const auto flat = get<double>(g, name, kSampleWidth, what);
        v.clear();
        for (std::size_t k = 0; k < flat.size() / kSampleWidth; ++k)
            v.push_back(sample_from(flat.data() + k * kSampleWidth));
    } else if constexpr (std::is_same_v<T, std::deque<std::pair<double, double>>>) {
        const auto flat = get<double>(g, name, 2, what);
        v.clear();
        for (std::size_t k = 0; k + 1 < flat.size(); k += 2)
            v.emplace_back(flat[k], flat[k + 1]);
    } else if constexpr (std::is_same_v<T, double>) {
        v = hdf5::get_d(g, name, what);
    } else if constexpr (std::is_same_v<T, bool>) {
        v = hdf5::get_l(g, name, what) != 0;
    } else {
        static_assert(std::is_integral_v<T>, "a checkpoint field of a type not read here");
        v = static_cast<T>(hdf5::get_l(g, name, what));
    }
}

bool field_exists(const H5::Group& g, const std::string& name) {
    return g.attrExists(name) || g.nameExists(name);
}

// What a resumed run relies on: every particle array of one length, a consistent pair list.
void check_consistency(const RunCheckpoint& cp, const std::string& path) {
    const SimulationState& st = cp.simulation;
    const Particles& p = st.particles;
    const std::size_t n = p.radius.size();
    for (std::size_t size :
         {p.s.size(), p.x.size(), p.u.size(), p.omega.size(), p.force.size(), p.torque.size(),
          p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(), st.ids.size()})
        if (size != n)
            throw InputError(path + ": checkpoint particle arrays differ in length");
    const PairList& pairs = st.neighbors.pairs;
    if (pairs.row_start.size() != n + 1 || pairs.col_start.size() != n + 1 ||
        pairs.image.size() != pairs.j.size() || pairs.col_pair.size() != pairs.j.size())
        throw InputError(path + ": checkpoint pair list is inconsistent");
}

} // namespace

void write_checkpoint(H5::H5File& file, const RunConfig& config, const RunCheckpoint& checkpoint) {
    H5::Group g = file.createGroup("/checkpoint");
    H5::Group cfg = g.createGroup("config");
    write_config(cfg, config);
    visit_checkpoint_fields(checkpoint, [&](const char* name, const auto& v, Stored) {
        write_field(g, name, v);
    });
}

void write_checkpoint_file(const std::string& path, const RunConfig& config,
                           const RunCheckpoint& checkpoint) {
    hdf5::write_file(path, [&](H5::H5File& file) { write_checkpoint(file, config, checkpoint); });
}

SavedRun read_checkpoint(const std::string& path) {
    SavedRun saved;
    hdf5::read_group(path, "/checkpoint", "read the checkpoint", [&](const H5::Group& g) {
        saved.config = read_config(g.openGroup("config"), path);
        const std::string what = path + ": checkpoint";
        visit_checkpoint_fields(saved.checkpoint, [&](const char* name, auto& v, Stored stored) {
            if (stored == Stored::optional && !field_exists(g, name))
                return; // keeps the default, what runs before the field had
            read_field(g, name, v, what);
        });
        check_consistency(saved.checkpoint, path);
    });
    return saved;
}

} // namespace flowarrest::sim

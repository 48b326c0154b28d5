#include "sim/trajectory_io.hpp"

#include "sim/run_config_fields.hpp"

#include "common/errors.hpp"

#include <H5Cpp.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <type_traits>

namespace flowarrest::sim {

namespace {

// Every dataset is one chunk with HDF5's Fletcher-32 checksum, so that damaged raw data is an
// error on reading instead of a silently different state (metadata carries its own checksums
// (HDF5's file format 1.0 has none for its metadata, see write_run_file). Empty datasets stay
// contiguous.
// The whole file is checksummed too: HDF5's file format 1.0 has no checksums on its metadata,
// and a damaged object header can make HDF5 loop or misread (measured). The first 512 bytes
// are an HDF5 user block holding "flowarrest run file", then "fnv1a64 " and the FNV-1a
// 64-bit hash of every byte after the user block; readers check it before HDF5 sees the file.
constexpr std::size_t kUserBlock = 512;
const std::string kHdf5Signature("\x89HDF\r\n\x1a\n", 8); // at byte 0 or after a user block
constexpr const char* kUserBlockTag = "flowarrest run file\n";

std::uint64_t fnv1a64(const char* data, std::size_t size, std::uint64_t h = 14695981039346656037ull) {
    for (std::size_t k = 0; k < size; ++k) {
        h ^= static_cast<unsigned char>(data[k]);
        h *= 1099511628211ull;
    }
    return h;
}

// Throws InputError when the file carries a checksum that does not match; files written
// before the checksum existed (HDF5 signature at byte 0) pass unchecked.
void verify_file_checksum(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char head[kUserBlock + 8] = {};
    in.read(head, kUserBlock + 8);
    const std::string tag(kUserBlockTag);
    if (in.gcount() < static_cast<std::streamsize>(tag.size()) ||
        std::string(head, tag.size()) != tag) {
        // HDF5 after a 512-byte user block is this format: its header must be there (a
        // damaged one let HDF5 parse a damaged file, and loop: found by bench/fuzz.sh).
        if (in.gcount() == static_cast<std::streamsize>(kUserBlock + 8) &&
            std::string(head + kUserBlock, 8) == kHdf5Signature)
            throw InputError(path + ": damaged header (no checksum)");
        return; // an older run file (HDF5 at byte 0), or not one (HDF5 will say)
    }
    in.clear();
    in.seekg(static_cast<std::streamoff>(kUserBlock));
    if (!in)
        throw InputError(path + ": truncated (shorter than its header)");
    const std::string rest(head + tag.size(), kUserBlock - tag.size());
    unsigned long long stored = 0;
    if (std::sscanf(rest.c_str(), "fnv1a64 %16llx", &stored) != 1)
        throw InputError(path + ": damaged header (no checksum)");
    std::uint64_t h = 14695981039346656037ull;
    std::vector<char> buffer(1 << 16);
    while (in) {
        in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        h = fnv1a64(buffer.data(), static_cast<std::size_t>(in.gcount()), h);
    }
    if (h != stored)
        throw InputError(path + ": damaged or truncated (checksum mismatch)");
}

H5::DSetCreatPropList checksummed(int rank, const hsize_t* dims) {
    H5::DSetCreatPropList p;
    for (int k = 0; k < rank; ++k)
        if (dims[k] == 0)
            return p;
    p.setChunk(rank, dims);
    p.setFletcher32();
    return p;
}


void attr_double(H5::H5Object& obj, const std::string& name, double v) {
    obj.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_DOUBLE, &v);
}
void attr_long(H5::H5Object& obj, const std::string& name, long v) {
    const long long x = v;
    obj.createAttribute(name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_LLONG, &x);
}
void attr_string(H5::H5Object& obj, const std::string& name, const std::string& v) {
    H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, v);
}

// An H5MD time-dependent element: {step, time, value} with value of shape [T] + extent.
void write_element(H5::Group& parent, const std::string& name,
                   const std::vector<RunSample>& samples, double dt,
                   const std::vector<hsize_t>& extent,
                   const std::function<void(const RunSample&, double*)>& get) {
    H5::Group g = parent.createGroup(name);
    const hsize_t count = samples.size();
    std::vector<long long> step(count);
    std::vector<double> time(count);
    std::size_t per = 1;
    for (auto e : extent)
        per *= e;
    std::vector<double> value(count * per);
    for (std::size_t k = 0; k < count; ++k) {
        step[k] = std::llround(samples[k].t / dt);
        time[k] = samples[k].t;
        get(samples[k], value.data() + k * per);
    }
    H5::DataSpace s1(1, &count);
    g.createDataSet("step", H5::PredType::NATIVE_LLONG, s1, checksummed(1, &count))
        .write(step.data(), H5::PredType::NATIVE_LLONG);
    g.createDataSet("time", H5::PredType::NATIVE_DOUBLE, s1, checksummed(1, &count))
        .write(time.data(), H5::PredType::NATIVE_DOUBLE);
    std::vector<hsize_t> dims{count};
    dims.insert(dims.end(), extent.begin(), extent.end());
    H5::DataSpace sv(static_cast<int>(dims.size()), dims.data());
    g.createDataSet("value", H5::PredType::NATIVE_DOUBLE, sv,
                    checksummed(static_cast<int>(dims.size()), dims.data()))
        .write(value.data(), H5::PredType::NATIVE_DOUBLE);
}

void matrix_into(const Mat3& m, double* out) {
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            out[3 * a + b] = m(a, b); // row-major [row][column]
}

// Raw arrays for the checkpoint: doubles, 32-bit integers, bytes.
template <class T> const H5::PredType& h5_type();
template <> const H5::PredType& h5_type<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <> const H5::PredType& h5_type<std::int32_t>() { return H5::PredType::NATIVE_INT32; }
template <> const H5::PredType& h5_type<std::uint8_t>() { return H5::PredType::NATIVE_UINT8; }

template <class T>
void put(H5::Group& g, const std::string& name, const T* data, std::size_t rows, std::size_t cols) {
    const hsize_t dims[2] = {rows, cols};
    H5::DataSpace space(2, dims);
    H5::DataSet ds = g.createDataSet(name, h5_type<T>(), space, checksummed(2, dims));
    if (rows * cols > 0)
        ds.write(data, h5_type<T>());
}
template <class T>
std::vector<T> get(const H5::Group& g, const std::string& name, std::size_t cols,
                   const std::string& path) {
    if (!g.nameExists(name))
        throw InputError(path + ": checkpoint has no " + name);
    H5::DataSet ds = g.openDataSet(name);
    hsize_t dims[2] = {0, 0};
    if (ds.getSpace().getSimpleExtentNdims() != 2)
        throw InputError(path + ": checkpoint " + name + " is not 2-d");
    ds.getSpace().getSimpleExtentDims(dims);
    if (dims[1] != cols)
        throw InputError(path + ": checkpoint " + name + " has the wrong shape");
    std::vector<T> out(dims[0] * dims[1]);
    if (!out.empty())
        ds.read(out.data(), h5_type<T>());
    return out;
}
void put_vec3(H5::Group& g, const std::string& name, const std::vector<Vec3>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const auto& x : v)
        flat.insert(flat.end(), {x[0], x[1], x[2]});
    put(g, name, flat.data(), v.size(), 3);
}
std::vector<Vec3> get_vec3(const H5::Group& g, const std::string& name, const std::string& path) {
    const auto flat = get<double>(g, name, 3, path);
    std::vector<Vec3> v(flat.size() / 3);
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    return v;
}
void put_mat(H5::Group& g, const std::string& name, const Mat3& m) {
    double flat[9];
    matrix_into(m, flat);
    put(g, name, flat, 3, 3);
}
Mat3 get_mat(const H5::Group& g, const std::string& name, const std::string& path) {
    const auto flat = get<double>(g, name, 3, path);
    if (flat.size() != 9)
        throw InputError(path + ": checkpoint " + name + " is not 3x3");
    Mat3 m;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            m(a, b) = flat[static_cast<std::size_t>(3 * a + b)];
    return m;
}
void put_d(H5::Group& g, const std::string& name, double v) { attr_double(g, name, v); }
void put_l(H5::Group& g, const std::string& name, long v) { attr_long(g, name, v); }
double get_d(const H5::Group& g, const std::string& name, const std::string& path) {
    if (!g.attrExists(name))
        throw InputError(path + ": checkpoint has no attribute " + name);
    double v;
    g.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
    return v;
}
std::string get_s(const H5::Group& g, const std::string& name, const std::string& path) {
    if (!g.attrExists(name))
        throw InputError(path + ": checkpoint has no attribute " + name);
    H5::Attribute a = g.openAttribute(name);
    if (a.getTypeClass() != H5T_STRING)
        throw InputError(path + ": checkpoint attribute " + name + " is not a string");
    std::string v;
    a.read(a.getStrType(), v);
    return v;
}
long get_l(const H5::Group& g, const std::string& name, const std::string& path) {
    if (!g.attrExists(name))
        throw InputError(path + ": checkpoint has no attribute " + name);
    long long v;
    g.openAttribute(name).read(H5::PredType::NATIVE_LLONG, &v);
    return static_cast<long>(v);
}

// An enum attribute: written by name; the oldest run files hold some as the ordinal of
// EnumValues' frozen order (sim/run_config_fields.hpp).
template <class E> E get_enum(const H5::Group& g, const std::string& name, const std::string& path) {
    if (!g.attrExists(name))
        throw InputError(path + ": checkpoint has no attribute " + name);
    if (g.openAttribute(name).getTypeClass() == H5T_STRING) {
        const std::string text = get_s(g, name, path);
        if (const auto e = enum_from_name<E>(text))
            return *e;
        throw InputError(path + ": checkpoint " + name + " '" + text + "' is unknown");
    }
    const long k = get_l(g, name, path);
    const auto& all = EnumValues<E>::all;
    if (k < 0 || k >= static_cast<long>(std::size(all)))
        throw InputError(path + ": checkpoint " + name + " " + std::to_string(k) + " is invalid");
    return all[k];
}

constexpr std::size_t kSampleWidth = 12 + 27;
void sample_into(const RunSample& s, double* out) {
    const double v[12] = {
        s.t,  s.gamma_dot, s.volumetric_rate,  s.gamma_dot_full,   s.phi,          s.p, s.tau,
        s.mu, s.Z,         s.sliding_fraction, s.ke_translational, s.ke_rotational};
    for (int k = 0; k < 12; ++k)
        out[k] = v[k];
    matrix_into(s.h, out + 12);
    matrix_into(s.cauchy, out + 21);
    matrix_into(s.pk2, out + 30);
}
RunSample sample_from(const double* in) {
    RunSample s;
    double* fields[12] = {&s.t,
                          &s.gamma_dot,
                          &s.volumetric_rate,
                          &s.gamma_dot_full,
                          &s.phi,
                          &s.p,
                          &s.tau,
                          &s.mu,
                          &s.Z,
                          &s.sliding_fraction,
                          &s.ke_translational,
                          &s.ke_rotational};
    for (int k = 0; k < 12; ++k)
        *fields[k] = in[k];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            s.h(a, b) = in[12 + 3 * a + b];
            s.cauchy(a, b) = in[21 + 3 * a + b];
            s.pk2(a, b) = in[30 + 3 * a + b];
        }
    return s;
}

void write_config(H5::Group& g, const RunConfig& c) {
    visit_config_fields(c, [&](const char* name, const auto& v, Stored) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
            put_d(g, name, v);
        else if constexpr (std::is_same_v<T, std::string>)
            attr_string(g, name, v);
        else if constexpr (std::is_enum_v<T>)
            attr_string(g, name, to_string(v)); // by name: an ordinal would change with the enum
        else
            put_l(g, name, static_cast<long>(v));
    });
}

RunConfig read_config(const H5::Group& g, const std::string& path) {
    RunConfig c;
    visit_config_fields(c, [&](const char* name, auto& v, Stored stored) {
        if (stored == Stored::optional && !g.attrExists(name))
            return;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
            v = get_d(g, name, path);
        else if constexpr (std::is_same_v<T, std::string>)
            v = get_s(g, name, path);
        else if constexpr (std::is_enum_v<T>)
            v = get_enum<T>(g, name, path);
        else
            v = static_cast<T>(get_l(g, name, path));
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

void write_checkpoint(H5::H5File& file, const ArrestRun& run) {
    const RunCheckpoint cp = run.checkpoint();
    H5::Group g = file.createGroup("/checkpoint");
    H5::Group cfg = g.createGroup("config");
    write_config(cfg, run.config());
    const SimulationState& st = cp.simulation;
    const Particles& p = st.particles;
    const std::size_t n = p.size();
    for (const auto& [name, v] : {std::pair{"s", &p.s}, std::pair{"x", &p.x}, std::pair{"u", &p.u},
                                  std::pair{"omega", &p.omega}, std::pair{"force", &p.force},
                                  std::pair{"torque", &p.torque}})
        put_vec3(g, name, *v);
    for (const auto& [name, v] :
         {std::pair{"radius", &p.radius}, std::pair{"mass", &p.mass},
          std::pair{"inv_mass", &p.inv_mass}, std::pair{"inv_inertia", &p.inv_inertia}})
        put(g, name, v->data(), n, 1);
    put(g, "ids", st.ids.data(), n, 1);
    put_mat(g, "h", st.h);
    put_mat(g, "L", st.L);
    const auto& nb = st.neighbors;
    put(g, "row_start", nb.pairs.row_start.data(), nb.pairs.row_start.size(), 1);
    put(g, "pair_j", nb.pairs.j.data(), nb.pairs.j.size(), 1);
    put(g, "pair_image", nb.pairs.image.data(), nb.pairs.image.size(), 1);
    put(g, "col_start", nb.pairs.col_start.data(), nb.pairs.col_start.size(), 1);
    put(g, "col_pair", nb.pairs.col_pair.data(), nb.pairs.col_pair.size(), 1);
    put_vec3(g, "s_at_build", nb.s_at_build);
    put_mat(g, "h_at_build", nb.h_at_build);
    put_mat(g, "h_inv_at_build", nb.h_inv_at_build);
    put_d(g, "r_list", nb.r_list);
    std::vector<Vec3> springs;
    for (const auto& sp : st.springs)
        springs.push_back(sp.xi);
    put_vec3(g, "springs", springs);
    put_mat(g, "virial", st.sums.virial);
    put_d(g, "potential_energy", st.sums.potential_energy);
    put_l(g, "contacts", st.sums.contacts);
    put_l(g, "sliding", st.sums.sliding);
    put_d(g, "max_overlap_ratio", st.sums.max_overlap_ratio);
    put_l(g, "max_overlap_i", st.sums.max_overlap_i);
    put_l(g, "max_overlap_j", st.sums.max_overlap_j);
    put_l(g, "step", st.step);
    put_l(g, "rebuilds", st.rebuilds);
    put_l(g, "reductions", st.reductions);
    put_l(g, "last_sort_step", st.last_sort_step);
    put_mat(g, "reference_cell", cp.reference_cell);
    put_l(g, "half_kicks", cp.half_kicks);
    put_l(g, "quench_remaining", cp.quench_remaining);
    put_l(g, "detector_mobile", cp.detector.mobile ? 1 : 0);
    put_d(g, "detector_t_c", cp.detector.t_c);
    put_d(g, "detector_t_sustained", cp.detector.t_sustained);
    put_d(g, "detector_below_since", cp.detector.below_since);
    std::vector<double> samples(cp.progress.samples.size() * kSampleWidth);
    for (std::size_t k = 0; k < cp.progress.samples.size(); ++k)
        sample_into(cp.progress.samples[k], samples.data() + k * kSampleWidth);
    put(g, "samples", samples.data(), cp.progress.samples.size(), kSampleWidth);
    std::vector<double> history;
    for (const auto& [t, mu] : cp.progress.mu_history)
        history.insert(history.end(), {t, mu});
    put(g, "mu_history", history.data(), cp.progress.mu_history.size(), 2);
    put_l(g, "sample_index", cp.progress.sample_index);
    put_l(g, "finished", cp.progress.finished ? 1 : 0);
    put_l(g, "runaway", cp.progress.runaway ? 1 : 0);
    put_d(g, "wall_seconds", cp.progress.wall_seconds);
    put_d(g, "mu_at_arrest", cp.progress.mu_at_arrest);
    put_d(g, "mu_window_used", cp.progress.mu_window_used);
}

} // namespace

void write_run_file(const std::string& path, const ArrestRun& run, const ParameterList& parameters,
                    const std::string& program_version) {
    const std::string tmp = path + ".tmp";
    H5::Exception::dontPrint();
    // The file is built in memory (HDF5's core driver, no backing store) and then written with
    // plain stdio: a full disk or an I/O error is then one checked write, not a failure inside
    // HDF5's close, after which HDF5 1.10's H5File destructor closes again and crashes
    // (measured: SIGSEGV in H5F__close on a full tmpfs).
    std::vector<char> image;
    try {
        H5::FileAccPropList in_memory;
        in_memory.setCore(1 << 20, false);
        // The default (1.0) file format: its metadata has no checksums, but the newer
        // checksummed superblocks (v2, v3) come out of H5Fget_file_image with a wrong checksum
        // in HDF5 1.10.8 (measured: "incorrect metadata checksum" on reading).
        H5::FileCreatPropList with_user_block;
        with_user_block.setUserblock(kUserBlock);
        H5::H5File file(tmp, H5F_ACC_TRUNC, with_user_block, in_memory);
        {
            H5::Group h5md = file.createGroup("/h5md");
            const int version[2] = {1, 1};
            const hsize_t two = 2;
            h5md.createAttribute("version", H5::PredType::NATIVE_INT, H5::DataSpace(1, &two))
                .write(H5::PredType::NATIVE_INT, version);
            H5::Group author = h5md.createGroup("author");
            attr_string(author, "name", "flowarrest user");
            H5::Group creator = h5md.createGroup("creator");
            attr_string(creator, "name", "flowarrest simulate");
            attr_string(creator, "version", program_version);
        }
        const auto& samples = run.samples();
        const double dt = run.config().sim.dt;
        {
            H5::Group particles = file.createGroup("/particles");
            H5::Group all = particles.createGroup("all");
            H5::Group box = all.createGroup("box");
            const long long dim = 3;
            box.createAttribute("dimension", H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR))
                .write(H5::PredType::NATIVE_LLONG, &dim);
            H5::StrType type(H5::PredType::C_S1, 9);
            const hsize_t three = 3;
            const char boundary[3][9] = {"periodic", "periodic", "periodic"};
            box.createAttribute("boundary", type, H5::DataSpace(1, &three)).write(type, boundary);
            // Edge vectors as rows of value[k]: row i is cell vector i (the columns of h).
            write_element(box, "edges", samples, dt, {3, 3}, [](const RunSample& s, double* out) {
                matrix_into(s.h.transpose(), out);
            });
        }
        {
            H5::Group obs = file.createGroup("/observables");
            using Getter = double RunSample::*;
            const std::pair<const char*, Getter> scalars[] = {
                {"gamma_dot", &RunSample::gamma_dot},
                {"volumetric_rate", &RunSample::volumetric_rate},
                {"gamma_dot_full", &RunSample::gamma_dot_full},
                {"phi", &RunSample::phi},
                {"p", &RunSample::p},
                {"tau", &RunSample::tau},
                {"mu", &RunSample::mu},
                {"Z", &RunSample::Z},
                {"sliding_fraction", &RunSample::sliding_fraction},
                {"ke_translational", &RunSample::ke_translational},
                {"ke_rotational", &RunSample::ke_rotational}};
            for (const auto& scalar : scalars) {
                const auto member = scalar.second; // (clang 14 cannot capture a binding)
                write_element(obs, scalar.first, samples, dt, {},
                              [member](const RunSample& s, double* out) { *out = s.*member; });
            }
            write_element(obs, "cauchy_stress", samples, dt, {3, 3},
                          [](const RunSample& s, double* out) { matrix_into(s.cauchy, out); });
            write_element(obs, "pk2_stress", samples, dt, {3, 3},
                          [](const RunSample& s, double* out) { matrix_into(s.pk2, out); });
        }
        {
            H5::Group par = file.createGroup("/parameters");
            for (const auto& [name, value] : parameters)
                attr_string(par, name, value);
            attr_string(par, "program_version", program_version); // the seed is in the list
        }
        {
            const RunResult r = run.result();
            H5::Group res = file.createGroup("/result");
            const RunRecord record = make_run_record(run);
            visit_record_fields(record, [&](RecordFieldName name, const auto& v) {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, double>)
                    attr_double(res, name.attribute, v);
                else
                    attr_long(res, name.attribute, static_cast<long>(v));
            });
            attr_double(res, "t_c_sustained", r.t_c_sustained);
            attr_double(res, "t_c_first_crossing", r.t_c_first_crossing);
            attr_double(res, "t_end", r.t_end);
            attr_string(res, "end", r.arrested ? "arrested" : r.runaway ? "runaway" : "t_max");
            attr_double(res, "mu_window", r.mu_window_used);
        }
        write_checkpoint(file, run);
        file.flush(H5F_SCOPE_GLOBAL);
        const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
        if (size <= 0)
            throw IoError(tmp + ": HDF5 could not build the file image");
        image.resize(static_cast<std::size_t>(size));
        if (H5Fget_file_image(file.getId(), image.data(), image.size()) != size)
            throw IoError(tmp + ": HDF5 could not copy the file image");
        file.close();
    } catch (const H5::Exception& e) {
        throw IoError(tmp + ": HDF5 write failed: " + e.getDetailMsg());
    }
    {
        // The image HDF5 returns starts at the superblock; the file has its user block first.
        if (image.size() >= 8 && std::string(image.data(), 8) == kHdf5Signature)
            image.insert(image.begin(), kUserBlock, '\0');
        std::fill(image.begin(), image.begin() + kUserBlock, '\0');
        const std::uint64_t h = fnv1a64(image.data() + kUserBlock, image.size() - kUserBlock);
        char header[96];
        const int n = std::snprintf(header, sizeof header, "%sfnv1a64 %016llx\n", kUserBlockTag,
                                    static_cast<unsigned long long>(h));
        std::copy(header, header + n, image.begin());
    }
    {
        std::FILE* out = std::fopen(tmp.c_str(), "wb");
        if (!out)
            throw IoError(tmp + ": cannot open for writing: " + std::strerror(errno));
        const bool written = std::fwrite(image.data(), 1, image.size(), out) == image.size();
        const int write_errno = errno;
        const bool flushed = written && std::fflush(out) == 0 && fsync(fileno(out)) == 0;
        const int flush_errno = errno;
        const bool closed = std::fclose(out) == 0;
        if (!(written && flushed && closed)) {
            const int e = !written ? write_errno : !flushed ? flush_errno : errno;
            std::filesystem::remove(tmp);
            throw IoError(tmp + ": write failed: " + std::strerror(e));
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp);
        throw IoError(path + ": cannot rename " + tmp + ": " + ec.message());
    }
}

bool is_hdf5_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char head[kUserBlock + 8] = {};
    in.read(head, sizeof head);
    const auto got = in.gcount();
    // HDF5's signature is at byte 0, or after a user block (ours: 512 bytes).
    return (got >= 8 && std::string(head, 8) == kHdf5Signature) ||
           (got >= static_cast<std::streamsize>(sizeof head) &&
            std::string(head + kUserBlock, 8) == kHdf5Signature);
}

RunRecord read_run_record(const std::string& path) {
    H5::Exception::dontPrint();
    std::error_code exists_error;
    if (!std::filesystem::is_regular_file(path, exists_error))
        throw InputError(path + ": no such file");
    verify_file_checksum(path);
    RunRecord r;
    try {
        H5::H5File file(path, H5F_ACC_RDONLY);
        if (!file.nameExists("/result"))
            throw InputError(path + ": no /result group (not a simulate run file)");
        H5::Group res = file.openGroup("/result");
        auto d = [&](const char* name) {
            if (!res.attrExists(name))
                throw InputError(path + ": /result has no attribute " + name);
            double v;
            res.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
            return v;
        };
        auto l = [&](const char* name) {
            if (!res.attrExists(name))
                throw InputError(path + ": /result has no attribute " + name);
            long long v;
            res.openAttribute(name).read(H5::PredType::NATIVE_LLONG, &v);
            return v;
        };
        visit_record_fields(r, [&](RecordFieldName name, auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double>)
                v = d(name.attribute);
            else if constexpr (std::is_same_v<T, bool>)
                v = l(name.attribute) != 0;
            else
                v = static_cast<T>(l(name.attribute));
        });
    } catch (const H5::Exception& e) {
        throw InputError(path + ": cannot read as a simulate run file: " + e.getDetailMsg());
    }
    return r;
}

} // namespace flowarrest::sim

namespace flowarrest::sim {

SavedRun read_checkpoint(const std::string& path) {
    H5::Exception::dontPrint();
    std::error_code exists_error;
    if (!std::filesystem::is_regular_file(path, exists_error))
        throw InputError(path + ": no such file");
    verify_file_checksum(path);
    SavedRun saved;
    try {
        H5::H5File file(path, H5F_ACC_RDONLY);
        if (!file.nameExists("/checkpoint"))
            throw InputError(path + ": no /checkpoint group (not a simulate run file)");
        H5::Group g = file.openGroup("/checkpoint");
        saved.config = read_config(g.openGroup("config"), path);
        RunCheckpoint& cp = saved.checkpoint;
        SimulationState& st = cp.simulation;
        Particles& p = st.particles;
        p.s = get_vec3(g, "s", path);
        p.x = get_vec3(g, "x", path);
        p.u = get_vec3(g, "u", path);
        p.omega = get_vec3(g, "omega", path);
        p.force = get_vec3(g, "force", path);
        p.torque = get_vec3(g, "torque", path);
        p.radius = get<double>(g, "radius", 1, path);
        p.mass = get<double>(g, "mass", 1, path);
        p.inv_mass = get<double>(g, "inv_mass", 1, path);
        p.inv_inertia = get<double>(g, "inv_inertia", 1, path);
        st.ids = get<std::int32_t>(g, "ids", 1, path);
        const std::size_t n = p.radius.size();
        for (std::size_t size :
             {p.s.size(), p.x.size(), p.u.size(), p.omega.size(), p.force.size(), p.torque.size(),
              p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(), st.ids.size()})
            if (size != n)
                throw InputError(path + ": checkpoint particle arrays differ in length");
        st.h = get_mat(g, "h", path);
        st.L = get_mat(g, "L", path);
        auto& nb = st.neighbors;
        nb.pairs.row_start = get<std::int32_t>(g, "row_start", 1, path);
        nb.pairs.j = get<std::int32_t>(g, "pair_j", 1, path);
        nb.pairs.image = get<std::uint8_t>(g, "pair_image", 1, path);
        nb.pairs.col_start = get<std::int32_t>(g, "col_start", 1, path);
        nb.pairs.col_pair = get<std::int32_t>(g, "col_pair", 1, path);
        if (nb.pairs.row_start.size() != n + 1 || nb.pairs.col_start.size() != n + 1 ||
            nb.pairs.image.size() != nb.pairs.j.size() ||
            nb.pairs.col_pair.size() != nb.pairs.j.size())
            throw InputError(path + ": checkpoint pair list is inconsistent");
        nb.s_at_build = get_vec3(g, "s_at_build", path);
        nb.h_at_build = get_mat(g, "h_at_build", path);
        nb.h_inv_at_build = get_mat(g, "h_inv_at_build", path);
        nb.r_list = get_d(g, "r_list", path);
        for (const auto& xi : get_vec3(g, "springs", path))
            st.springs.push_back({xi});
        st.sums.virial = get_mat(g, "virial", path);
        st.sums.potential_energy = get_d(g, "potential_energy", path);
        st.sums.contacts = get_l(g, "contacts", path);
        st.sums.sliding = get_l(g, "sliding", path);
        st.sums.max_overlap_ratio = get_d(g, "max_overlap_ratio", path);
        st.sums.max_overlap_i = static_cast<int>(get_l(g, "max_overlap_i", path));
        st.sums.max_overlap_j = static_cast<int>(get_l(g, "max_overlap_j", path));
        st.step = get_l(g, "step", path);
        st.rebuilds = get_l(g, "rebuilds", path);
        st.reductions = get_l(g, "reductions", path);
        st.last_sort_step = get_l(g, "last_sort_step", path);
        cp.reference_cell = get_mat(g, "reference_cell", path);
        cp.half_kicks = get_l(g, "half_kicks", path);
        // Absent before the volume quench existed (then off, so never armed).
        // Absent before the volume quench existed (then off: nothing left to quench).
        cp.quench_remaining =
            g.attrExists("quench_remaining") ? get_l(g, "quench_remaining", path) : 0;
        cp.detector.mobile = get_l(g, "detector_mobile", path) != 0;
        cp.detector.t_c = get_d(g, "detector_t_c", path);
        cp.detector.t_sustained = get_d(g, "detector_t_sustained", path);
        cp.detector.below_since = get_d(g, "detector_below_since", path);
        const auto samples = get<double>(g, "samples", kSampleWidth, path);
        for (std::size_t k = 0; k < samples.size() / kSampleWidth; ++k)
            cp.progress.samples.push_back(sample_from(samples.data() + k * kSampleWidth));
        const auto history = get<double>(g, "mu_history", 2, path);
        for (std::size_t k = 0; k + 1 < history.size(); k += 2)
            cp.progress.mu_history.emplace_back(history[k], history[k + 1]);
        cp.progress.sample_index = get_l(g, "sample_index", path);
        cp.progress.finished = get_l(g, "finished", path) != 0;
        cp.progress.runaway = get_l(g, "runaway", path) != 0;
        cp.progress.wall_seconds = get_d(g, "wall_seconds", path);
        cp.progress.mu_at_arrest = get_d(g, "mu_at_arrest", path);
        cp.progress.mu_window_used = get_d(g, "mu_window_used", path);
    } catch (const H5::Exception& e) {
        throw InputError(path + ": cannot read the checkpoint: " + e.getDetailMsg());
    }
    return saved;
}

} // namespace flowarrest::sim

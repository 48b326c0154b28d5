#include "sim/trajectory_io.hpp"

#include "sim/checkpoint_io.hpp"
#include "sim/hdf5_support.hpp"

#include <cmath>
#include <functional>
#include <type_traits>

namespace flowarrest::sim {

namespace {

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
    g.createDataSet("step", H5::PredType::NATIVE_LLONG, s1, hdf5::checksummed(1, &count))
        .write(step.data(), H5::PredType::NATIVE_LLONG);
    g.createDataSet("time", H5::PredType::NATIVE_DOUBLE, s1, hdf5::checksummed(1, &count))
        .write(time.data(), H5::PredType::NATIVE_DOUBLE);
    std::vector<hsize_t> dims{count};
    dims.insert(dims.end(), extent.begin(), extent.end());
    H5::DataSpace sv(static_cast<int>(dims.size()), dims.data());
    g.createDataSet("value", H5::PredType::NATIVE_DOUBLE, sv,
                    hdf5::checksummed(static_cast<int>(dims.size()), dims.data()))
        .write(value.data(), H5::PredType::NATIVE_DOUBLE);
}

// /h5md: the format's version, author and creator.
void write_h5md_header(H5::H5File& file, const std::string& program_version) {
    H5::Group h5md = file.createGroup("/h5md");
    const int version[2] = {1, 1};
    const hsize_t two = 2;
    h5md.createAttribute("version", H5::PredType::NATIVE_INT, H5::DataSpace(1, &two))
        .write(H5::PredType::NATIVE_INT, version);
    H5::Group author = h5md.createGroup("author");
    hdf5::put_s(author, "name", "flowarrest user");
    H5::Group creator = h5md.createGroup("creator");
    hdf5::put_s(creator, "name", "flowarrest simulate");
    hdf5::put_s(creator, "version", program_version);
}

// /particles/all/box: the cell per sample.
void write_box(H5::H5File& file, const std::vector<RunSample>& samples, double dt) {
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
        hdf5::matrix_into(s.h.transpose(), out);
    });
}

// /observables: one H5MD element per sampled quantity.
void write_observables(H5::H5File& file, const std::vector<RunSample>& samples, double dt) {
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
                  [](const RunSample& s, double* out) { hdf5::matrix_into(s.cauchy, out); });
    write_element(obs, "pk2_stress", samples, dt, {3, 3},
                  [](const RunSample& s, double* out) { hdf5::matrix_into(s.pk2, out); });
}

void write_parameters(H5::H5File& file, const ParameterList& parameters,
                      const std::string& program_version) {
    H5::Group par = file.createGroup("/parameters");
    for (const auto& [name, value] : parameters)
        hdf5::put_s(par, name, value);
    hdf5::put_s(par, "program_version", program_version); // the seed is in the list
}

// /result: the record (sim/run_record.hpp) and how the run ended.
void write_result(H5::H5File& file, const ArrestRun& run) {
    const RunResult r = run.result();
    H5::Group res = file.createGroup("/result");
    const RunRecord record = make_run_record(run);
    visit_record_fields(record, [&](RecordFieldName name, const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
            hdf5::put_d(res, name.attribute, v);
        else
            hdf5::put_l(res, name.attribute, static_cast<long>(v));
    });
    hdf5::put_d(res, "t_c_sustained", r.t_c_sustained);
    hdf5::put_d(res, "t_c_first_crossing", r.t_c_first_crossing);
    hdf5::put_d(res, "t_end", r.t_end);
    hdf5::put_s(res, "end", r.arrested ? "arrested" : r.runaway ? "runaway" : "t_max");
    hdf5::put_d(res, "mu_window", r.mu_window_used);
}

} // namespace

void write_run_file(const std::string& path, const ArrestRun& run, const ParameterList& parameters,
                    const std::string& program_version) {
    hdf5::write_file(path, [&](H5::H5File& file) {
        write_h5md_header(file, program_version);
        write_box(file, run.samples(), run.config().sim.dt);
        write_observables(file, run.samples(), run.config().sim.dt);
        write_parameters(file, parameters, program_version);
        write_result(file, run);
        write_checkpoint(file, run.config(), run.checkpoint());
    });
}

bool is_hdf5_file(const std::string& path) { return hdf5::is_hdf5(path); }

RunRecord read_run_record(const std::string& path) {
    RunRecord r;
    hdf5::read_group(path, "/result", "read as a simulate run file", [&](const H5::Group& res) {
        const std::string what = path + ": /result";
        visit_record_fields(r, [&](RecordFieldName name, auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double>)
                v = hdf5::get_d(res, name.attribute, what);
            else if constexpr (std::is_same_v<T, bool>)
                v = hdf5::get_l(res, name.attribute, what) != 0;
            else
                v = static_cast<T>(hdf5::get_l(res, name.attribute, what));
        });
    });
    return r;
}

} // namespace flowarrest::sim

#include "sim/trajectory_io.hpp"

#include "common/errors.hpp"

#include <H5Cpp.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

namespace flowarrest::sim {

namespace {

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
    g.createDataSet("step", H5::PredType::NATIVE_LLONG, s1)
        .write(step.data(), H5::PredType::NATIVE_LLONG);
    g.createDataSet("time", H5::PredType::NATIVE_DOUBLE, s1)
        .write(time.data(), H5::PredType::NATIVE_DOUBLE);
    std::vector<hsize_t> dims{count};
    dims.insert(dims.end(), extent.begin(), extent.end());
    H5::DataSpace sv(static_cast<int>(dims.size()), dims.data());
    g.createDataSet("value", H5::PredType::NATIVE_DOUBLE, sv)
        .write(value.data(), H5::PredType::NATIVE_DOUBLE);
}

void matrix_into(const Mat3& m, double* out) {
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            out[3 * a + b] = m(a, b); // row-major [row][column]
}

} // namespace

void write_run_file(const std::string& path, const ArrestRun& run, const ParameterList& parameters,
                    const std::string& program_version) {
    const std::string tmp = path + ".tmp";
    H5::Exception::dontPrint();
    try {
        H5::H5File file(tmp, H5F_ACC_TRUNC);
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
            for (const auto& [name, member] : scalars)
                write_element(obs, name, samples, dt, {},
                              [member](const RunSample& s, double* out) { *out = s.*member; });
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
            attr_long(res, "arrested", r.arrested ? 1 : 0);
            attr_double(res, "t_c", r.arrested ? r.t_c : r.t_end);
            attr_double(res, "t_c_sustained", r.t_c_sustained);
            attr_double(res, "t_end", r.t_end);
            attr_double(res, "t_max", r.t_max);
            attr_long(res, "steps", r.steps);
            attr_double(res, "mu", r.mu);
            attr_double(res, "mu_window", r.mu_window_used);
            attr_double(res, "phi", r.phi);
            attr_double(res, "Z", r.Z);
            attr_double(res, "wall_seconds", r.wall_seconds);
            attr_double(res, "mu_s", run.config().sim.contact.mu_s);
            attr_double(res, "tau_a", run.config().tau_a);
            attr_double(res, "p_a", run.config().p_a);
            attr_long(res, "N", run.config().n);
            attr_long(res, "seed", static_cast<long>(run.config().seed));
        }
        file.close();
    } catch (const H5::Exception& e) {
        std::filesystem::remove(tmp);
        throw IoError(tmp + ": HDF5 write failed: " + e.getDetailMsg());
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
    char signature[8] = {};
    in.read(signature, 8);
    return in && std::string(signature, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

RunRecord read_run_record(const std::string& path) {
    H5::Exception::dontPrint();
    RunRecord r;
    try {
        H5::H5File file(path, H5F_ACC_RDONLY);
        if (!file.nameExists("/result"))
            throw IoError(path + ": no /result group (not a simulate run file)");
        H5::Group res = file.openGroup("/result");
        auto d = [&](const char* name) {
            if (!res.attrExists(name))
                throw IoError(path + ": /result has no attribute " + name);
            double v;
            res.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
            return v;
        };
        auto l = [&](const char* name) {
            if (!res.attrExists(name))
                throw IoError(path + ": /result has no attribute " + name);
            long long v;
            res.openAttribute(name).read(H5::PredType::NATIVE_LLONG, &v);
            return v;
        };
        r.mu_s = d("mu_s");
        r.tau_a = d("tau_a");
        r.p_a = d("p_a");
        r.n = static_cast<long>(l("N"));
        r.seed = static_cast<unsigned long long>(l("seed"));
        r.arrested = l("arrested") != 0;
        r.t_c = d("t_c");
        r.t_max = d("t_max");
        r.mu = d("mu");
        r.phi = d("phi");
        r.Z = d("Z");
        r.steps = static_cast<long>(l("steps"));
        r.wall_seconds = d("wall_seconds");
    } catch (const H5::Exception& e) {
        throw IoError(path + ": cannot read as a simulate run file: " + e.getDetailMsg());
    }
    return r;
}

} // namespace flowarrest::sim

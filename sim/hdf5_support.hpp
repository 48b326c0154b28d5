#pragma once
// hdf5_support: what the run file's writers and readers share (sim/run_file.cpp,
// sim/checkpoint_io.cpp, sim/config_io.cpp): the whole-file checksum, the in-memory build and
// the atomic write, typed attributes and checksummed 2-d datasets. Private to sim/: with the
// three files above, the only code that includes HDF5.
#include "sim/types.hpp"

#include "common/errors.hpp"

#include <H5Cpp.h>

#include <cstdint>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

namespace flowarrest::sim::hdf5 {

// Builds an HDF5 file in memory with fill(file), then writes it to path (through path.tmp,
// renamed) behind a 512-byte user block carrying the FNV-1a 64 checksum of the rest. Throws
// IoError naming the file on any failure; no partial file is left.
void write_file(const std::string& path, const std::function<void(H5::H5File&)>& fill);

// Throws InputError when the file does not exist or its checksum does not match; files
// written before the checksum existed (HDF5 signature at byte 0) pass unchecked.
void verify_file(const std::string& path);

// Checks path (verify_file), opens its group `name` ("/checkpoint") and calls read(group).
// Throws InputError: "<path>: no <name> group (not a simulate run file)", or for any HDF5
// failure inside, "<path>: cannot <doing>: <HDF5's message>".
void read_group(const std::string& path, const std::string& name, const std::string& doing,
                const std::function<void(const H5::Group&)>& read);

// True when the file starts with the HDF5 signature (at byte 0 or after our user block).
bool is_hdf5(const std::string& path);

// Each dataset is one chunk with HDF5's Fletcher-32 checksum (empty ones stay contiguous).
H5::DSetCreatPropList checksummed(int rank, const hsize_t* dims);

void put_d(H5::H5Object& obj, const std::string& name, double v);
void put_l(H5::H5Object& obj, const std::string& name, long v);
void put_s(H5::H5Object& obj, const std::string& name, const std::string& v);
// Readers of attributes; `what` names the group in messages ("path: checkpoint").
double get_d(const H5::H5Object& g, const std::string& name, const std::string& what);
long get_l(const H5::H5Object& g, const std::string& name, const std::string& what);
std::string get_s(const H5::H5Object& g, const std::string& name, const std::string& what);
bool is_string(const H5::H5Object& g, const std::string& name);

void matrix_into(const Mat3& m, double* out); // row-major [row][column]
Mat3 matrix_from(const double* in);

// Raw 2-d arrays [rows][cols] of doubles, 32-bit integers or bytes.
template <class T> const H5::PredType& h5_type();
template <> inline const H5::PredType& h5_type<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <> inline const H5::PredType& h5_type<std::int32_t>() { return H5::PredType::NATIVE_INT32; }
template <> inline const H5::PredType& h5_type<std::uint8_t>() { return H5::PredType::NATIVE_UINT8; }

template <class T>
void put(H5::Group& g, const std::string& name, const T* data, std::size_t rows, std::size_t cols) {
    const hsize_t dims[2] = {rows, cols};
    H5::DataSpace space(2, dims);
    H5::DataSet ds = g.createDataSet(name, h5_type<T>(), space, checksummed(2, dims));
    if (rows * cols > 0)
        ds.write(data, h5_type<T>());
}
// Throws InputError (`what` has no NAME, is not 2-d, has not `cols` columns).
template <class T>
std::vector<T> get(const H5::Group& g, const std::string& name, std::size_t cols,
                   const std::string& what) {
    if (!g.nameExists(name))
        throw InputError(what + " has no " + name);
    H5::DataSet ds = g.openDataSet(name);
    hsize_t dims[2] = {0, 0};
    if (ds.getSpace().getSimpleExtentNdims() != 2)
        throw InputError(what + " " + name + " is not 2-d");
    ds.getSpace().getSimpleExtentDims(dims);
    if (dims[1] != cols)
        throw InputError(what + " " + name + " has the wrong shape");
    std::vector<T> out(dims[0] * dims[1]);
    if (!out.empty())
        ds.read(out.data(), h5_type<T>());
    return out;
}

} // namespace flowarrest::sim::hdf5

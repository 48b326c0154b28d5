#include "sim/hdf5_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace flowarrest::sim::hdf5 {

namespace {

// HDF5's file format 1.0 has no checksums on its metadata, and a damaged object header can
// make HDF5 loop or misread (measured). So the whole file is checksummed: the first 512 bytes
// are an HDF5 user block holding "flowarrest run file", then "fnv1a64 " and the FNV-1a 64-bit
// hash of every byte after the user block; readers check it before HDF5 sees the file.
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

void write_bytes_atomically(const std::string& path, const std::vector<char>& image) {
    const std::string tmp = path + ".tmp";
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

} // namespace

void write_file(const std::string& path, const std::function<void(H5::H5File&)>& fill) {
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
        fill(file);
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
    // The image HDF5 returns starts at the superblock; the file has its user block first.
    if (image.size() >= 8 && std::string(image.data(), 8) == kHdf5Signature)
        image.insert(image.begin(), kUserBlock, '\0');
    std::fill(image.begin(), image.begin() + kUserBlock, '\0');
    const std::uint64_t h = fnv1a64(image.data() + kUserBlock, image.size() - kUserBlock);
    char header[96];
    const int n = std::snprintf(header, sizeof header, "%sfnv1a64 %016llx\n", kUserBlockTag,
                                static_cast<unsigned long long>(h));
    std::copy(header, header + n, image.begin());
    write_bytes_atomically(path, image);
}

void verify_file(const std::string& path) {
    std::error_code exists_error;
    if (!std::filesystem::is_regular_file(path, exists_error))
        throw InputError(path + ": no such file");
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

void read_group(const std::string& path, const std::string& name, const std::string& doing,
                const std::function<void(const H5::Group&)>& read) {
    H5::Exception::dontPrint();
    verify_file(path);
    try {
        H5::H5File file(path, H5F_ACC_RDONLY);
        if (!file.nameExists(name))
            throw InputError(path + ": no " + name + " group (not a simulate run file)");
        read(file.openGroup(name));
    } catch (const H5::Exception& e) {
        throw InputError(path + ": cannot " + doing + ": " + e.getDetailMsg());
    }
}

bool is_hdf5(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char head[kUserBlock + 8] = {};
    in.read(head, sizeof head);
    const auto got = in.gcount();
    // HDF5's signature is at byte 0, or after a user block (ours: 512 bytes).
    return (got >= 8 && std::string(head, 8) == kHdf5Signature) ||
           (got >= static_cast<std::streamsize>(sizeof head) &&
            std::string(head + kUserBlock, 8) == kHdf5Signature);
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

void put_d(H5::H5Object& obj, const std::string& name, double v) {
    obj.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_DOUBLE, &v);
}
void put_l(H5::H5Object& obj, const std::string& name, long v) {
    const long long x = v;
    obj.createAttribute(name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_LLONG, &x);
}
void put_s(H5::H5Object& obj, const std::string& name, const std::string& v) {
    H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, v);
}

double get_d(const H5::H5Object& g, const std::string& name, const std::string& what) {
    if (!g.attrExists(name))
        throw InputError(what + " has no attribute " + name);
    double v;
    g.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
    return v;
}
long get_l(const H5::H5Object& g, const std::string& name, const std::string& what) {
    if (!g.attrExists(name))
        throw InputError(what + " has no attribute " + name);
    long long v;
    g.openAttribute(name).read(H5::PredType::NATIVE_LLONG, &v);
    return static_cast<long>(v);
}
std::string get_s(const H5::H5Object& g, const std::string& name, const std::string& what) {
    if (!g.attrExists(name))
        throw InputError(what + " has no attribute " + name);
    H5::Attribute a = g.openAttribute(name);
    if (a.getTypeClass() != H5T_STRING)
        throw InputError(what + " attribute " + name + " is not a string");
    std::string v;
    a.read(a.getStrType(), v);
    return v;
}
bool is_string(const H5::H5Object& g, const std::string& name) {
    return g.openAttribute(name).getTypeClass() == H5T_STRING;
}

void matrix_into(const Mat3& m, double* out) {
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            out[3 * a + b] = m(a, b);
}
Mat3 matrix_from(const double* in) {
    Mat3 m;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            m(a, b) = in[3 * a + b];
    return m;
}

} // namespace flowarrest::sim::hdf5

#include "sim/xyz_dump.hpp"

#include "common/errors.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>

namespace flowarrest::sim {

namespace {
void put(std::ofstream& out, double v) {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.write(buffer, r.ptr - buffer);
}
} // namespace

XyzDump::XyzDump(const std::string& path) : path_(path), out_(path + ".tmp", std::ios::trunc) {
    if (!out_)
        throw IoError(path + ".tmp: cannot open for writing");
}

void XyzDump::write_frame(const Simulation& sim) {
    const Particles& p = sim.particles();
    const Cell& cell = sim.cell();
    const Mat3& h = cell.h();
    const Mat3& L = cell.velocity_gradient();
    std::vector<std::size_t> by_id(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        by_id[static_cast<std::size_t>(sim.ids()[k])] = k;
    out_ << p.size() << "\nLattice=\"";
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) {
            put(out_, h(r, c)); // cell vector c = column c of h
            out_ << (c == 2 && r == 2 ? "\"" : " ");
        }
    out_ << " Properties=id:I:1:radius:R:1:pos:R:3:velo:R:3 Time=";
    put(out_, sim.time());
    out_ << " pbc=\"T T T\"\n";
    for (std::size_t id = 0; id < p.size(); ++id) {
        const std::size_t k = by_id[id];
        Vec3 s = p.s[k];
        for (int a = 0; a < 3; ++a)
            s[a] -= std::floor(s[a]);
        const Vec3 x = h * s;
        const Vec3 v = p.u[k] + L * x;
        out_ << id << ' ';
        put(out_, p.radius[k]);
        for (int a = 0; a < 3; ++a) {
            out_ << ' ';
            put(out_, x[a]);
        }
        for (int a = 0; a < 3; ++a) {
            out_ << ' ';
            put(out_, v[a]);
        }
        out_ << '\n';
    }
    if (!out_)
        throw IoError(path_ + ".tmp: write failed");
}

void XyzDump::finish() {
    out_.close();
    if (!out_)
        throw IoError(path_ + ".tmp: write failed");
    std::error_code ec;
    std::filesystem::rename(path_ + ".tmp", path_, ec);
    if (ec)
        throw IoError(path_ + ": cannot rename: " + ec.message());
    finished_ = true;
}

XyzDump::~XyzDump() {
    if (!finished_) {
        out_.close();
        std::error_code ec;
        std::filesystem::remove(path_ + ".tmp", ec);
    }
}

} // namespace flowarrest::sim

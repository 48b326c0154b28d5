#include "sim/cell.hpp"

#include "common/errors.hpp"

#include <cmath>
#include <sstream>

namespace flowarrest::sim {

namespace {
std::string format_matrix_entry(const char* name, double value) {
    std::ostringstream os;
    os.precision(17);
    os << name << " = " << value;
    return os.str();
}
} // namespace

std::vector<std::string> Cell::validate(const Mat3& h) {
    std::vector<std::string> problems;
    if (!h.allFinite()) {
        problems.push_back("cell matrix h has a non-finite entry");
        return problems;
    }
    if (h(1, 0) != 0.0 || h(2, 0) != 0.0 || h(2, 1) != 0.0)
        problems.push_back("cell matrix h must be upper-triangular (got h(1,0), h(2,0), h(2,1) = " +
                           std::to_string(h(1, 0)) + ", " + std::to_string(h(2, 0)) + ", " +
                           std::to_string(h(2, 1)) + ")");
    const char* names[3] = {"cell edge Lx", "cell edge Ly", "cell edge Lz"};
    for (int k = 0; k < 3; ++k)
        if (!(h(k, k) > 0.0))
            problems.push_back(format_matrix_entry(names[k], h(k, k)) +
                               " must be > 0 (singular or inverted cell)");
    return problems;
}

Cell::Cell(const Mat3& h, const Mat3& velocity_gradient) {
    set_h(h);
    set_velocity_gradient(velocity_gradient);
}

void Cell::set_h(const Mat3& h) {
    throw_if_invalid(validate(h));
    h_ = h;
    h_inv_ = h.inverse();
    volume_ = h(0, 0) * h(1, 1) * h(2, 2);
}

void Cell::set_velocity_gradient(const Mat3& L) {
    if (!L.allFinite())
        throw NumericalError("cell velocity gradient L is not finite");
    if (L(1, 0) != 0.0 || L(2, 0) != 0.0 || L(2, 1) != 0.0)
        throw ConfigError("cell velocity gradient L must be upper-triangular, like h");
    L_ = L;
}

Vec3 Cell::perpendicular_widths() const {
    return {1.0 / h_inv_.row(0).norm(), 1.0 / h_inv_.row(1).norm(), 1.0 / h_inv_.row(2).norm()};
}

Vec3 Cell::minimum_image(const Vec3& s_i, const Vec3& s_j) const {
    Vec3 ds = s_i - s_j;
    for (int k = 0; k < 3; ++k)
        ds[k] -= std::nearbyint(ds[k]);
    return h_ * ds;
}

bool Cell::needs_reduction() const {
    return std::abs(h_(1, 2)) > kFlipTilt * h_(1, 1) || std::abs(h_(0, 2)) > kFlipTilt * h_(0, 0) ||
           std::abs(h_(0, 1)) > kFlipTilt * h_(0, 0);
}

Mat3i Cell::reduce() {
    // Column operations in the order of LAMMPS: yz (c -= k b) first, since it changes xz,
    // then xz (c -= k a), then xy (b -= k a).
    Mat3i M = Mat3i::Identity();
    Mat3 h = h_;
    const int k_yz = static_cast<int>(std::nearbyint(h(1, 2) / h(1, 1)));
    if (k_yz != 0) {
        h.col(2) -= k_yz * h.col(1);
        M.col(2) -= k_yz * M.col(1);
    }
    const int k_xz = static_cast<int>(std::nearbyint(h(0, 2) / h(0, 0)));
    if (k_xz != 0) {
        h.col(2) -= k_xz * h.col(0);
        M.col(2) -= k_xz * M.col(0);
    }
    const int k_xy = static_cast<int>(std::nearbyint(h(0, 1) / h(0, 0)));
    if (k_xy != 0) {
        h.col(1) -= k_xy * h.col(0);
        M.col(1) -= k_xy * M.col(0);
    }
    // The lower triangle and diagonal are untouched by these operations.
    set_h(h);
    return M;
}

Mat3 exp_upper_triangular(const Mat3& A, double t) {
    const Mat3 At = A * t;
    const Mat3 At2 = At * At;
    return Mat3::Identity() + At + 0.5 * At2 + (1.0 / 6.0) * At2 * At + (1.0 / 24.0) * At2 * At2;
}

} // namespace flowarrest::sim

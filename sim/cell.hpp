#pragma once
// cell: the periodic cell as a value. Owns every use of h: volume, real <-> scaled coordinates,
// minimum image, perpendicular widths and lattice reduction.
//
// h = [a b c] holds the cell vectors as columns and is upper-triangular (LAMMPS convention:
// h = [[Lx, xy, xz], [0, Ly, yz], [0, 0, Lz]]), which removes the three rigid rotations and
// leaves 6 degrees of freedom. Any triclinic cell can be rotated into this form.
// L = hdot h^-1 is the velocity gradient of the affine flow (also upper-triangular);
// a point at r moves with velocity L r plus its peculiar velocity.
#include "sim/types.hpp"

#include <string>
#include <vector>

namespace flowarrest::sim {

class Cell {
  public:
    Cell() : Cell(Mat3::Identity()) {}
    explicit Cell(const Mat3& h, const Mat3& velocity_gradient = Mat3::Zero());
    static Cell cube(double edge) { return Cell(edge * Mat3::Identity()); }

    const Mat3& h() const { return h_; }
    const Mat3& h_inv() const { return h_inv_; }
    const Mat3& velocity_gradient() const { return L_; }
    Mat3 h_dot() const { return L_ * h_; }
    double volume() const { return volume_; }

    // Replaces h; throws ConfigError if h is not a valid cell (see validate).
    void set_h(const Mat3& h);
    void set_velocity_gradient(const Mat3& L);

    Vec3 to_real(const Vec3& s) const { return h_ * s; }
    Vec3 to_scaled(const Vec3& r) const { return h_inv_ * r; }

    // Distances between opposite faces: w_k = 1 / |row_k(h^-1)|.
    Vec3 perpendicular_widths() const;

    // Minimum-image separation of two scaled positions, as a real vector. Rounding in scaled
    // coordinates is exact for every pair closer than half the smallest perpendicular width.
    Vec3 minimum_image(const Vec3& s_i, const Vec3& s_j) const;

    // Tilt beyond this fraction of the edge triggers a lattice reduction (LAMMPS uses 0.6
    // to leave hysteresis between flips).
    static constexpr double kFlipTilt = 0.6;
    bool needs_reduction() const;

    // Lattice reduction h -> h M (M unimodular, integer, unit upper-triangular) that brings
    // every tilt into [-1/2, 1/2] of its edge. Returns M; scaled coordinates must be mapped
    // with s -> M^-1 s by the caller. The velocity gradient is unchanged (hdot' h'^-1 = L).
    Mat3i reduce();

    // Problems with a candidate h, each a sentence naming the entry and its value.
    static std::vector<std::string> validate(const Mat3& h);

  private:
    Mat3 h_;
    Mat3 h_inv_;
    Mat3 L_ = Mat3::Zero();
    double volume_ = 1.0;
};

// exp(A t) for an upper-triangular A by a Taylor series to fourth order: exact for nilpotent
// A (simple shear) and accurate to (|A| t)^5 / 120 otherwise.
Mat3 exp_upper_triangular(const Mat3& A, double t);

} // namespace flowarrest::sim

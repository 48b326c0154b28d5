#include "sim/preparation.hpp"

#include "common/errors.hpp"

#include "sim/random.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace flowarrest::sim {

double cube_edge_for_packing_fraction(const Particles& p, double phi) {
    return std::cbrt(solid_volume(p) / phi);
}

void random_insertion(Particles& p, const Cell& cell, std::uint64_t seed,
                      long max_attempts_per_particle) {
    const std::size_t n = p.size();
    if (n == 0)
        return;
    const double max_diameter = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
    const Vec3 widths = cell.perpendicular_widths();
    if (!(max_diameter < 0.5 * widths.minCoeff()))
        throw ConfigError("cell too small for random insertion: smallest width " +
                          std::to_string(widths.minCoeff()) + " must exceed two diameters");
    // Grid of bins at least one diameter thick; a placed sphere is checked against 27 bins.
    int nb[3];
    for (int k = 0; k < 3; ++k)
        nb[k] = std::max(1, static_cast<int>(widths[k] / max_diameter));
    std::vector<std::vector<std::int32_t>> bins(static_cast<std::size_t>(nb[0] * nb[1] * nb[2]));
    auto bin_coord = [&](const Vec3& s, int k) {
        return std::min(nb[k] - 1, static_cast<int>(s[k] * nb[k]));
    };

    std::mt19937_64 rng(seed);
    for (std::size_t i = 0; i < n; ++i) {
        bool placed = false;
        for (long attempt = 0; attempt < max_attempts_per_particle && !placed; ++attempt) {
            const Vec3 s{uniform01(rng), uniform01(rng), uniform01(rng)};
            const int b[3] = {bin_coord(s, 0), bin_coord(s, 1), bin_coord(s, 2)};
            bool overlaps = false;
            for (int d0 = -1; d0 <= 1 && !overlaps; ++d0)
                for (int d1 = -1; d1 <= 1 && !overlaps; ++d1)
                    for (int d2 = -1; d2 <= 1 && !overlaps; ++d2) {
                        const int c0 = (b[0] + d0 + nb[0]) % nb[0];
                        const int c1 = (b[1] + d1 + nb[1]) % nb[1];
                        const int c2 = (b[2] + d2 + nb[2]) % nb[2];
                        for (auto j :
                             bins[static_cast<std::size_t>((c0 * nb[1] + c1) * nb[2] + c2)]) {
                            const double contact =
                                p.radius[i] + p.radius[static_cast<std::size_t>(j)];
                            if (cell.minimum_image(s, p.s[static_cast<std::size_t>(j)])
                                    .squaredNorm() < contact * contact) {
                                overlaps = true;
                                break;
                            }
                        }
                    }
            if (!overlaps) {
                p.s[i] = s;
                bins[static_cast<std::size_t>((b[0] * nb[1] + b[1]) * nb[2] + b[2])].push_back(
                    static_cast<std::int32_t>(i));
                placed = true;
            }
        }
        if (!placed)
            throw ConfigError("random insertion failed to place particle " + std::to_string(i) +
                              " after " + std::to_string(max_attempts_per_particle) +
                              " attempts: the packing fraction is too high for insertion");
        p.x[i] = cell.to_real(p.s[i]);
        p.u[i].setZero();
        p.omega[i].setZero();
    }
}

} // namespace flowarrest::sim

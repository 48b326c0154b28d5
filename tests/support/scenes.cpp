#include "support/scenes.hpp"

#include "sim/cell_driver.hpp"
#include "sim/preparation.hpp"
#include "sim/random.hpp"

#include <cmath>
#include <random>

namespace flowarrest::testing {

using namespace sim;

namespace {
// Symmetric uniform variable with unit variance.
double unit_uniform(std::mt19937_64& rng) { return std::sqrt(12.0) * (uniform01(rng) - 0.5); }
} // namespace

GasScene make_gas(long n, double phi, std::uint64_t seed, double v_rms, double spin) {
    Particles p = make_polydisperse({n, 0.1, 1.0}, seed);
    Cell cell = Cell::cube(cube_edge_for_packing_fraction(p, phi));
    random_insertion(p, cell, seed + 1000);
    std::mt19937_64 rng(seed + 2000);
    Vec3 mean = Vec3::Zero();
    double mass = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.u[i] = v_rms * Vec3(unit_uniform(rng), unit_uniform(rng), unit_uniform(rng));
        if (spin > 0.0)
            p.omega[i] = spin * Vec3(unit_uniform(rng), unit_uniform(rng), unit_uniform(rng));
        mean += p.mass[i] * p.u[i];
        mass += p.mass[i];
    }
    for (auto& u : p.u)
        u -= mean / mass; // zero total momentum
    return {std::move(p), cell};
}

std::unique_ptr<Simulation> make_dense(long n, double phi_final, std::uint64_t seed,
                                       const SimulationParams& params, long compress_steps) {
    Particles p = make_polydisperse({n, 0.1, 1.0}, seed);
    const double phi_insert = 0.3;
    Cell cell = Cell::cube(cube_edge_for_packing_fraction(p, phi_insert));
    random_insertion(p, cell, seed + 1000);
    SimulationParams prep = params;
    ContactParams frictionless = params.contact;
    frictionless.mu_s = 0.0;
    prep.contact = frictionless;
    const double rate =
        std::log(phi_final / phi_insert) / (3.0 * static_cast<double>(compress_steps) * prep.dt);
    auto sim = std::make_unique<Simulation>(
        std::move(p), cell, prep,
        std::make_unique<PrescribedDeformation>(PrescribedDeformation::isotropic(-rate)));
    sim->run(compress_steps);
    sim->set_driver(std::make_unique<PrescribedDeformation>(PrescribedDeformation::none()));
    sim->set_drag(0.1);
    sim->run(1000);
    sim->set_drag(params.drag);
    sim->set_contact_params(params.contact);
    return sim;
}

GasScene compressed_fcc(int k, double spacing, double v) {
    Particles p = make_polydisperse({4L * k * k * k, 0.0, 1.0}, 1);
    const double a = spacing * std::sqrt(2.0); // cubic lattice constant
    const Cell cell = Cell::cube(a * k);
    const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    std::size_t i = 0;
    for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
            for (int z = 0; z < k; ++z)
                for (const Vec3& b : basis) {
                    p.s[i] = (Vec3(x, y, z) + b) / k;
                    const double t = static_cast<double>(i);
                    p.u[i] = v * Vec3(std::sin(t), std::cos(3.0 * t), std::sin(7.0 * t));
                    ++i;
                }
    return {std::move(p), cell};
}

} // namespace flowarrest::testing

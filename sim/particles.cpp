#include "sim/particles.hpp"

#include "sim/random.hpp"

#include <cmath>
#include <numbers>

namespace flowarrest::sim {

void Particles::resize(std::size_t n) {
    for (auto* v : {&s, &x, &u, &omega, &force, &torque})
        v->assign(n, Vec3::Zero());
    for (auto* v : {&radius, &mass, &inv_mass, &inv_inertia})
        v->assign(n, 0.0);
}

namespace {
template <class T>
void permute_array(std::vector<T>& v, const std::vector<std::int32_t>& new_to_old) {
    std::vector<T> out(v.size());
    for (std::size_t k = 0; k < v.size(); ++k)
        out[k] = v[static_cast<std::size_t>(new_to_old[k])];
    v.swap(out);
}
} // namespace

void Particles::permute(const std::vector<std::int32_t>& new_to_old) {
    for (auto* v : {&s, &x, &u, &omega, &force, &torque})
        permute_array(*v, new_to_old);
    for (auto* v : {&radius, &mass, &inv_mass, &inv_inertia})
        permute_array(*v, new_to_old);
}

std::vector<std::string> PolydispersityParams::validate() const {
    std::vector<std::string> problems;
    if (n <= 0)
        problems.push_back("number of particles N must be > 0 (got " + std::to_string(n) + ")");
    if (!(width >= 0.0 && width < 1.0))
        problems.push_back("polydispersity width must be in [0, 1) (got " + std::to_string(width) +
                           ")");
    if (!(mean_diameter > 0.0 && std::isfinite(mean_diameter)))
        problems.push_back("mean diameter must be > 0 (got " + std::to_string(mean_diameter) + ")");
    return problems;
}

double mean_cubed_diameter(double width) {
    if (width == 0.0)
        return 1.0;
    return (std::pow(1.0 + width, 4) - std::pow(1.0 - width, 4)) / (8.0 * width);
}

Particles make_polydisperse(const PolydispersityParams& params, std::uint64_t seed) {
    Particles p;
    const auto n = static_cast<std::size_t>(params.n);
    p.resize(n);
    std::mt19937_64 rng(seed);
    const double d = params.mean_diameter;
    const double density = 6.0 / (std::numbers::pi * mean_cubed_diameter(params.width) * d * d * d);
    for (std::size_t i = 0; i < n; ++i) {
        const double diameter = d * (1.0 - params.width + 2.0 * params.width * uniform01(rng));
        p.radius[i] = 0.5 * diameter;
        p.mass[i] = density * std::numbers::pi / 6.0 * diameter * diameter * diameter;
        p.inv_mass[i] = 1.0 / p.mass[i];
        p.inv_inertia[i] = 10.0 / (p.mass[i] * diameter * diameter);
    }
    return p;
}

double solid_volume(const Particles& p) {
    double v = 0.0;
    for (double r : p.radius)
        v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    return v;
}

} // namespace flowarrest::sim

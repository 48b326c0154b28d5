#include "sim/contact_model.hpp"

#include "common/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace flowarrest::sim {

namespace {
bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }
} // namespace

double contact_duration(const ContactParams& contact, double m_eff) {
    const double stiffness = std::max(contact.k_n, 3.5 * contact.k_t);
    const double omega2 = stiffness / m_eff - 0.25 * contact.gamma_n * contact.gamma_n;
    return omega2 > 0.0 ? std::acos(-1.0) / std::sqrt(omega2)
                        : std::numeric_limits<double>::infinity();
}

std::vector<std::string> ContactParams::validate() const {
    std::vector<std::string> problems;
    if (!(std::isfinite(k_n) && k_n > 0.0))
        problems.push_back(must_be("k_n", k_n, "> 0"));
    if (!finite_nonnegative(k_t))
        problems.push_back(must_be("k_t", k_t, ">= 0"));
    if (mu_s > 0.0 && !(k_t > 0.0))
        problems.push_back(must_be("k_t", k_t, "> 0 when mu_s > 0 (the spring sets F_t)"));
    if (!finite_nonnegative(gamma_n))
        problems.push_back(must_be("gamma_n", gamma_n, ">= 0"));
    if (!finite_nonnegative(gamma_t))
        problems.push_back(must_be("gamma_t", gamma_t, ">= 0"));
    if (!finite_nonnegative(mu_s))
        problems.push_back(must_be("mu_s", mu_s, ">= 0"));
    return problems;
}

const char* to_string(TorqueArm a) {
    return a == TorqueArm::radius ? "radius" : "contact_point";
}

} // namespace flowarrest::sim

#include "sim/arrest.hpp"

#include "common/errors.hpp"

#include <cmath>
#include <sstream>

namespace flowarrest::sim {

const char* to_string(ArrestRate r) { return r == ArrestRate::full ? "full" : "deviatoric"; }
const char* to_string(ArrestCriterion c) {
    return c == ArrestCriterion::sustained ? "sustained" : "first_crossing";
}
std::optional<ArrestRate> arrest_rate_from_string(const std::string& s) {
    for (auto r : {ArrestRate::deviatoric, ArrestRate::full})
        if (s == to_string(r))
            return r;
    return std::nullopt;
}
std::optional<ArrestCriterion> arrest_criterion_from_string(const std::string& s) {
    for (auto c : {ArrestCriterion::first_crossing, ArrestCriterion::sustained})
        if (s == to_string(c))
            return c;
    return std::nullopt;
}

std::vector<std::string> ArrestParams::validate() const {
    std::vector<std::string> problems;
    auto say = [&](const char* name, double v, const char* req) {
        problems.push_back(must_be(name, v, req));
    };
    if (!(std::isfinite(gamma_dot_min) && gamma_dot_min > 0.0))
        say("gamma_dot_min", gamma_dot_min, "> 0");
    if (!(std::isfinite(mobile_gamma_dot) && mobile_gamma_dot > gamma_dot_min))
        say("mobile_gamma_dot", mobile_gamma_dot, "> gamma_dot_min");
    if (!(std::isfinite(mobile_phi) && mobile_phi > 0.0))
        say("mobile_phi", mobile_phi, "> 0");
    if (!(std::isfinite(sustain_time) && sustain_time >= 0.0))
        say("sustain_time", sustain_time, ">= 0");
    if (criterion == ArrestCriterion::sustained && !(sustain_time > 0.0))
        say("sustain_time", sustain_time, "> 0 under the sustained arrest criterion");
    return problems;
}

bool ArrestDetector::update(double t, double gamma_dot, double phi) {
    if (!mobile_) {
        mobile_ = gamma_dot > params_.mobile_gamma_dot || phi > params_.mobile_phi;
        if (!mobile_)
            return false;
    }
    const bool below = gamma_dot < params_.gamma_dot_min;
    if (below) {
        if (!t_c_)
            t_c_ = t;
        if (below_since_ < 0.0)
            below_since_ = t;
        if (!t_sustained_ && t - below_since_ >= params_.sustain_time)
            t_sustained_ = below_since_;
    } else {
        below_since_ = -1.0;
    }
    return arrested();
}

ArrestDetector::State ArrestDetector::state() const {
    return {mobile_, t_c_.value_or(-1.0), t_sustained_.value_or(-1.0), below_since_};
}

void ArrestDetector::restore(const State& s) {
    mobile_ = s.mobile;
    t_c_ = s.t_c >= 0.0 ? std::optional<double>(s.t_c) : std::nullopt;
    t_sustained_ = s.t_sustained >= 0.0 ? std::optional<double>(s.t_sustained) : std::nullopt;
    below_since_ = s.below_since;
}

} // namespace flowarrest::sim

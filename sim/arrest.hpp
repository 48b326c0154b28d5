#pragma once
// arrest: detection of the arrest time t_c (the PRL: the first time the strain rate drops
// below 1e-9 sqrt(k_n/m)), after the system has become mobile (at t = 0, L = 0 and
// gamma_dot = 0 trivially), docs/method.md section 7.
#include <optional>
#include <string>
#include <vector>

namespace flowarrest::sim {

// Which strain rate the arrest test reads (docs/simulate.md, "Arrest under mixed control").
enum class ArrestRate {
    deviatoric, // sqrt(2 D':D'), docs/method.md section 4.1 (blind to a volume that still compacts)
    full,       // sqrt(2 D:D), the volume rate included
};
// When the rate counts as arrested.
enum class ArrestCriterion {
    first_crossing, // the PRL: the first time the rate is below the threshold
    sustained,      // the start of the first stretch of sustain_time below the threshold
};
const char* to_string(ArrestRate r);
const char* to_string(ArrestCriterion c);
std::optional<ArrestRate> arrest_rate_from_string(const std::string& s);
std::optional<ArrestCriterion> arrest_criterion_from_string(const std::string& s);

struct ArrestParams {
    double gamma_dot_min = 1e-9;    // arrest threshold, 1/tau0 (PRL)
    double mobile_gamma_dot = 1e-6; // the search starts once gamma_dot has exceeded this...
    double mobile_phi = 0.5;        // ...or once phi has exceeded this, whichever is first
    double sustain_time = 100.0;    // tau0: also record the first time gamma_dot stays below
                                    // the threshold this long (robustness check)
    ArrestRate rate = ArrestRate::deviatoric;
    ArrestCriterion criterion = ArrestCriterion::first_crossing;
    std::vector<std::string> validate() const;
};

// Fed every step with (t, gamma_dot, phi); no smoothing (the PRL's instantaneous criterion).
class ArrestDetector {
  public:
    explicit ArrestDetector(const ArrestParams& params = {}) : params_(params) {}
    // Returns true once t_c has been found (and stays true). Under the sustained criterion
    // that is sustain_time after t_c.
    bool update(double t, double gamma_dot, double phi);
    bool mobile() const { return mobile_; }
    bool arrested() const { return t_c().has_value(); }
    // The arrest time under the chosen criterion.
    std::optional<double> t_c() const {
        return params_.criterion == ArrestCriterion::sustained ? t_sustained_ : t_c_;
    }
    // The first time the rate was below the threshold (the PRL's t_c), whatever the criterion.
    std::optional<double> t_first_crossing() const { return t_c_; }
    // First t at which gamma_dot went below the threshold and stayed there sustain_time.
    std::optional<double> t_c_sustained() const { return t_sustained_; }
    const ArrestParams& params() const { return params_; }

    // State, for checkpoints.
    struct State {
        bool mobile = false;
        double t_c = -1, t_sustained = -1, below_since = -1;
    };
    State state() const;
    void restore(const State& s);

  private:
    ArrestParams params_;
    bool mobile_ = false;
    std::optional<double> t_c_, t_sustained_;
    double below_since_ = -1.0; // start of the current run of gamma_dot below threshold
};

} // namespace flowarrest::sim

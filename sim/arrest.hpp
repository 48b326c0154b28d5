#pragma once
// arrest: detection of the arrest time t_c (the PRL: the first time the strain rate drops
// below 1e-9 sqrt(k_n/m)), after the system has become mobile (at t = 0, L = 0 and
// gamma_dot = 0 trivially), METHOD.md section 7.
#include <optional>
#include <string>
#include <vector>

namespace flowarrest::sim {

struct ArrestParams {
    double gamma_dot_min = 1e-9;    // arrest threshold, 1/tau0 (PRL)
    double mobile_gamma_dot = 1e-6; // the search starts once gamma_dot has exceeded this...
    double mobile_phi = 0.5;        // ...or once phi has exceeded this, whichever is first
    double sustain_time = 100.0;    // tau0: also record the first time gamma_dot stays below
                                    // the threshold this long (robustness check)
    std::vector<std::string> validate() const;
};

// Fed every step with (t, gamma_dot, phi); no smoothing (the PRL's instantaneous criterion).
class ArrestDetector {
  public:
    explicit ArrestDetector(const ArrestParams& params = {}) : params_(params) {}
    // Returns true once t_c has been found (and stays true).
    bool update(double t, double gamma_dot, double phi);
    bool mobile() const { return mobile_; }
    bool arrested() const { return t_c_.has_value(); }
    std::optional<double> t_c() const { return t_c_; }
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

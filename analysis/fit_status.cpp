#include "analysis/fit_status.hpp"

namespace flowarrest::analysis {

const char* to_string(FitStatus status) {
    switch (status) {
    case FitStatus::ok:
        return "ok";
    case FitStatus::invalid_input:
        return "invalid_input";
    case FitStatus::degenerate:
        return "degenerate";
    case FitStatus::not_converged:
        return "not_converged";
    }
    return "unknown";
}

} // namespace flowarrest::analysis

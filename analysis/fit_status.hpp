#pragma once
// Status of a statistical fit. Fits never throw for bad data: they return a status and a
// message, and never leave NaN in their results.
#include <string>

namespace flowarrest::analysis {

enum class FitStatus {
    ok,
    invalid_input, // NaN, inf, non-positive times, mismatched lengths, empty input
    degenerate,    // the estimate does not exist or is on the boundary (all censored, s = 0)
    not_converged, // the optimiser stopped before its tolerance
};

const char* to_string(FitStatus status);

} // namespace flowarrest::analysis

#pragma once
// Typed errors thrown by every flowarrest library (header-only, shared by sim/ and analysis/). They
// carry a complete one-line message naming the parameter, file, step or particle at fault; the
// libraries never print or exit.
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace flowarrest {

// Invalid user input: a parameter out of range, an inconsistent configuration.
struct ConfigError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A run that blew up or a computation that produced a non-finite value.
struct NumericalError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A file that cannot be read, parsed or written.
struct IoError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// An input file that cannot be read or is not what it should be (truncated, corrupt, foreign,
// malformed): bad input, which the apps report like a bad option (exit 2), unlike a failure
// to write (IoError, exit 1).
struct InputError : IoError {
    using IoError::IoError;
};

// "name must be requirement (got value)", the value printed exactly.
inline std::string must_be(const std::string& name, double value, const char* requirement) {
    std::ostringstream os;
    os.precision(17);
    os << name << " must be " << requirement << " (got " << value << ")";
    return os.str();
}

// Throws ConfigError with all problems joined by "; " when the list is not empty.
inline void throw_if_invalid(const std::vector<std::string>& problems) {
    if (problems.empty())
        return;
    std::string message;
    for (const auto& p : problems) {
        if (!message.empty())
            message += "; ";
        message += p;
    }
    throw ConfigError(message);
}

} // namespace flowarrest

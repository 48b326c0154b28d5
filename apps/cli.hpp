#pragma once
// Shared by every flowarrest executable: --help/--version, the one-line error format, exit
// codes, exact number formatting and atomic output.
//   exit 0: success; 2: usage or configuration error; 1: runtime, numerical or I/O failure.
#include "common/errors.hpp"

#include <initializer_list>
#include <string>
#include <utility>
#include <string_view>

namespace flowarrest::cli {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;

// Thrown by apps for bad usage (unknown option, missing value): exit code 2.
struct UsageError : std::exception {
    explicit UsageError(std::string m) : message(std::move(m)) {}
    const char* what() const noexcept override { return message.c_str(); }
    std::string message;
};

// "<program>: error: <message>" on stderr, as one line.
void print_error(const std::string& program, const std::string& message);

// Shortest text that reads back to the same double (std::to_chars), never "nan" or "inf":
// non-finite values are an internal error and throw NumericalError.
std::string format_number(double value);

// Writes text to path atomically (path.tmp, then rename), or to stdout when path is "-".
// Throws IoError.
void write_output(const std::string& path, const std::string& text);

// The first %name% sequence in text (letters, digits, _), or empty. Boost.Program_options
// cannot format an error about a token that contains one (it loops), so input with one is
// refused before it is parsed.
std::string_view placeholder_in(std::string_view text);

// The choice named by `value` for option `--option`; anything else is a ConfigError naming the
// option and every allowed name. One home for every "string option to enum" of the apps.
template <class E>
E parse_choice(const std::string& option, const std::string& value,
               std::initializer_list<std::pair<const char*, E>> choices) {
    std::string names;
    for (const auto& [name, e] : choices) {
        if (value == name)
            return e;
        names += (names.empty() ? "" : ", ") + std::string(name);
    }
    throw ConfigError("--" + option + " must be one of " + names + " (got " + value + ")");
}

// Runs body, mapping exceptions to the error line and exit code.
int run_main(const std::string& program, int (*body)(int, char**), int argc, char** argv);

} // namespace flowarrest::cli

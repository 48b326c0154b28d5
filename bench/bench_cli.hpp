#pragma once
// The option loop of the bench programs: "--name value" pairs; a bad one gets one line naming
// it and exit code 2, as in the apps.
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

namespace flowarrest::bench {

[[noreturn]] inline void usage_error(const char* program, const std::string& message) {
    std::fprintf(stderr, "%s: error: %s\n", program, message.c_str());
    std::exit(2);
}

// Calls set(name, value) for every option; set reads the value with value() (std::sto* for
// numbers) and returns false for a name it does not know. --help prints usage and exits 0.
using OptionSetter =
    std::function<bool(const std::string& name, const std::function<std::string()>& value)>;

inline void parse_options(int argc, char** argv, const char* program, const char* usage,
                          const OptionSetter& set) {
    for (int k = 1; k < argc; ++k) {
        const std::string arg = argv[k];
        if (arg == "--help") {
            std::puts(usage);
            std::exit(0);
        }
        const std::function<std::string()> value = [&]() -> std::string {
            if (k + 1 >= argc)
                usage_error(program, arg + " needs a value");
            return argv[++k];
        };
        bool known = false;
        try {
            known = set(arg, value);
        } catch (const std::logic_error&) {
            usage_error(program, "bad value for " + arg);
        }
        if (!known)
            usage_error(program, "unknown option " + arg);
    }
}

} // namespace flowarrest::bench

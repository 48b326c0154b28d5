// libFuzzer target: the INI scene reader of simulate (apps/simulate_options), the same path
// `simulate --scene` takes: parse, convert, validate. Any input must give a configuration or
// a ConfigError (bad value, unknown key, out-of-range parameter), nothing else.
#include "apps/simulate_options.hpp"
#include "common/errors.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    try {
        flowarrest::cli::SimulateOptions options;
        const char* argv[] = {"simulate"};
        options.parse_command_line(1, argv);
        options.add_scene(in, "fuzz");
        options.finish();
        const auto problems = options.config().validate();
        if (problems.empty()) // a valid scene's parameters must print (no NaN, no throw)
            (void)flowarrest::cli::parameter_list(options.config());
    } catch (const flowarrest::ConfigError&) {
    } catch (const boost::program_options::error&) { // from notify: simulate maps it to exit 2
    }
    return 0;
}

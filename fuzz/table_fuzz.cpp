// libFuzzer target: the TSV/CSV/plain-number reader of postprocess and tabulate
// (apps/table_io). Any input must give a table or an InputError/IoError, nothing else.
#include "apps/table_io.hpp"
#include "common/errors.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    try {
        const auto t = flowarrest::cli::read_table(in, "fuzz");
        for (const auto& name : t.columns) {
            try {
                volatile double sum = 0;
                for (double v : t.column(name))
                    sum = sum + v;
            } catch (const flowarrest::IoError&) {
            }
        }
    } catch (const flowarrest::IoError&) {
    }
    return 0;
}

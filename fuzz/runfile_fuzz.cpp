// libFuzzer target: the HDF5 run-file readers (`simulate --resume`, `postprocess ensemble`).
// The input is written to a file and read back; any input must give a run or an IoError.
#include "common/errors.hpp"
#include "sim/trajectory_io.hpp"

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/flowarrest_fuzz_" + std::to_string(getpid()) + ".h5";
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        (void)flowarrest::sim::read_run_record(path);
    } catch (const flowarrest::IoError&) {
    }
    try {
        (void)flowarrest::sim::read_checkpoint(path);
    } catch (const flowarrest::IoError&) {
    } catch (const flowarrest::ConfigError&) {
    }
    return 0;
}

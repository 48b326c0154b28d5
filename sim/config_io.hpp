#pragma once
// config_io: a RunConfig as the attributes of one HDF5 group (the run file's
// /checkpoint/config), a loop over sim/run_config_fields.hpp. Enums are written by name.
#include "sim/arrest_run.hpp"

#include <H5Cpp.h>

#include <string>

namespace flowarrest::sim {

void write_config(H5::Group& g, const RunConfig& c);
// Fields absent from older run files get what those runs used. Throws InputError naming
// `path` and the missing or malformed attribute.
RunConfig read_config(const H5::Group& g, const std::string& path);

} // namespace flowarrest::sim

#pragma once
// checkpoint_io: the run's complete state and configuration as the run file's /checkpoint
// group, loops over sim/checkpoint_fields.hpp and sim/run_config_fields.hpp.
#include "sim/arrest_run.hpp"

#include <H5Cpp.h>

namespace flowarrest::sim {

void write_checkpoint(H5::H5File& file, const RunConfig& config, const RunCheckpoint& checkpoint);

} // namespace flowarrest::sim

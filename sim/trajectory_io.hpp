#pragma once
// trajectory_io: the run file (HDF5, H5MD conventions), the public face of the four units
// that include HDF5: sim/run_file.cpp (H5MD, /parameters, /result), sim/checkpoint_io.cpp
// (/checkpoint), sim/config_io.cpp (the RunConfig in it) and sim/hdf5_support.cpp (checksum,
// atomic write, typed attributes and datasets).
//
//   /h5md                     attrs version = [1, 1]; groups author, creator (name, version)
//   /particles/all/box        attrs dimension = 3, boundary = periodic x3
//   /particles/all/box/edges  {step, time, value[T][3][3]}: the cell matrix h per frame
//   /observables/<name>       {step, time, value[T] or value[T][3][3]} for gamma_dot,
//                             volumetric_rate, gamma_dot_full, phi, p, tau, mu, Z,
//                             sliding_fraction, ke_translational, ke_rotational,
//                             cauchy_stress, pk2_stress
//   /parameters               one attribute per parameter, the seed, the program version
//   /checkpoint               the full state and the configuration (see SavedRun)
//   /result                   attrs: the record's fields (sim/run_record.hpp: mu_s, tau_a, p_a,
//                             N, seed, arrested, t_c, t_max, mu, phi, Z, steps, wall_seconds)
//                             and t_c_sustained, t_c_first_crossing, t_end, end, mu_window
// Files are written to <path>.tmp and renamed, so a crash never leaves a partial file.
#include "sim/arrest_run.hpp"
#include "sim/run_record.hpp"

#include <map>
#include <string>

namespace flowarrest::sim {

// Parameters as text, in the order they should be shown (name -> value).
using ParameterList = std::vector<std::pair<std::string, std::string>>;

void write_run_file(const std::string& path, const ArrestRun& run, const ParameterList& parameters,
                    const std::string& program_version);

// The record (sim/run_record.hpp) of a run file's /result. Throws InputError naming the
// file and what is missing.
RunRecord read_run_record(const std::string& path);

// The run's complete state (/checkpoint) and configuration, written with every run file, so
// that a run continues bit for bit (simulate --resume) or is extended to a later t_max.
struct SavedRun {
    RunConfig config;
    RunCheckpoint checkpoint;
};
// Throws InputError naming the file and the missing or malformed item.
SavedRun read_checkpoint(const std::string& path);
// A file with only /checkpoint (what read_checkpoint reads); for tests and tools.
void write_checkpoint_file(const std::string& path, const RunConfig& config,
                           const RunCheckpoint& checkpoint);

// True when the file starts with the HDF5 signature.
bool is_hdf5_file(const std::string& path);

} // namespace flowarrest::sim

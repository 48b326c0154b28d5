#pragma once
// xyz_dump: an optional trajectory in extended XYZ (the Lattice/Properties header that OVITO,
// ASE and others read): one frame per time-series sample, particles in input (id) order,
// positions wrapped into the cell, full lab-frame velocities. Written to <path>.tmp and
// renamed by finish().
#include "sim/simulation.hpp"

#include <fstream>
#include <string>

namespace flowarrest::sim {

class XyzDump {
  public:
    explicit XyzDump(const std::string& path); // throws IoError
    void write_frame(const Simulation& sim);
    void finish(); // throws IoError; without it the .tmp file is removed
    ~XyzDump();

  private:
    std::string path_;
    std::ofstream out_;
    bool finished_ = false;
};

} // namespace flowarrest::sim

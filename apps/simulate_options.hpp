#pragma once
// simulate's configuration: one description of its options serves the command line and the
// INI scene file (key = value, the options' long names); finish() turns the values into a
// RunConfig. Kept out of simulate's main so that tests and the scene fuzzer use the same path.
#include "sim/arrest_run.hpp"
#include "sim/trajectory_io.hpp"

#include <boost/program_options.hpp>

#include <cstdint>
#include <istream>
#include <string>
#include <utility>
#include <vector>

namespace flowarrest::cli {

class SimulateOptions {
  public:
    SimulateOptions();
    // The option descriptions write into config_: neither copied nor moved.
    SimulateOptions(const SimulateOptions&) = delete;
    SimulateOptions& operator=(const SimulateOptions&) = delete;

    // argv[0] is the program's name. Throws boost::program_options::error (a usage error).
    void parse_command_line(int argc, const char* const* argv);
    // A scene's text; values already given (on the command line) win. Every value is
    // converted, even one the command line overrides. Throws ConfigError naming `source`.
    void add_scene(std::istream& in, const std::string& source);
    // The scene file at path ("scene <path>: ..." in errors).
    void add_scene_file(const std::string& path);
    // Converts the values into config(): derived ratios and the named choices. Throws
    // ConfigError naming the option. Does not validate the ranges (RunConfig::validate).
    void finish();

    const boost::program_options::variables_map& values() const { return vm_; }
    bool has(const std::string& name) const { return vm_.count(name) > 0; }
    // Given on the command line or in the scene, not its default.
    bool given(const std::string& name) const { return has(name) && !vm_[name].defaulted(); }
    const boost::program_options::options_description& general() const { return general_; }
    const boost::program_options::options_description& model() const { return model_; }
    sim::RunConfig& config() { return config_; }
    const sim::RunConfig& config() const { return config_; }
    // After finish(): the options the preset would have set that the scene or the command
    // line gave instead (their value wins), for a note on stderr: a preset shadowed by a
    // scene file is otherwise silent.
    const std::vector<std::string>& preset_shadowed() const { return preset_shadowed_; }

  private:
    sim::RunConfig config_;
    std::uint64_t seed_ = 1;
    boost::program_options::options_description general_;
    boost::program_options::options_description model_;
    boost::program_options::variables_map vm_;
    std::vector<std::string> preset_shadowed_;
};

// The presets of --preset: a name, what it is for, and the option values it sets.
struct Preset {
    std::string name, what;
    std::vector<std::pair<std::string, std::string>> values;
};
const std::vector<Preset>& presets();
std::string presets_help(); // for simulate --help

// Every parameter of a run as (name, text), as run files and time series headers record them.
sim::ParameterList parameter_list(const sim::RunConfig& c);

} // namespace flowarrest::cli

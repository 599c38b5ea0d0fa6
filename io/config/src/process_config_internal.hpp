#pragma once
// Private to auvgrav::io: the reader and writer of the processing-configuration keys (process_config.hpp),
// shared by process_config.cpp (stand-alone files) and scenario_file.cpp (the `process:` section).

#include "auvgrav/io/config/process_config.hpp"

#include "yaml_strict.hpp"

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace auvgrav::io::yaml_strict {

/// Where the paths in a configuration are relative to.
struct PathContext {
  std::string base_dir;  ///< folder of the file: relative prior_file / prior_scenario are taken from here
  std::string own_file;  ///< the file being read (a prior_scenario must not be the file itself); may be empty
};

/// Reads the keys of process_config.hpp from `node` (a map; nothing = every default) found at key path
/// `path` ("" for a stand-alone file, "process" in a scenario file). ProcessConfig::keys_set is relative to
/// `path`. Paths are resolved to absolute ones: against paths.base_dir, or against the current directory
/// when the value came from an override (a command-line path). Ends with EngineConfig::validate().
/// @throws ScenarioError naming the key (ctx gives the file and the override).
ProcessConfig read_process_config(const Ctx& ctx, const YAML::Node& node, const std::string& path,
                                  const PathContext& paths);

/// Writes every key at `indent` spaces, except that the keys listed in `omit_if_unset` which the config did
/// not set are written as one comment line (so a reader gets them unset again), and so are the keys of
/// `omit_with_reason` (key, why) that it did not set, each as its own comment line with the reason.
void write_process_keys(const ProcessConfig& config, std::ostream& out, int indent,
                        const std::vector<std::string>& omit_if_unset,
                        const std::vector<std::pair<std::string, std::string>>& omit_with_reason = {});

}  // namespace auvgrav::io::yaml_strict

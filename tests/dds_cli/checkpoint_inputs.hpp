// Inputs `auvgrav live --out OUT` has recorded so far, from OUT/checkpoint.json (0 while there is none):
// the dds_cli tests wait on it before they inject a fault.
#pragma once

#include "../support/files.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace auvgrav::test {

inline std::uint64_t checkpoint_inputs(const std::string& out) {
  try {
    const auto j = nlohmann::json::parse(slurp(std::filesystem::path(out) / "checkpoint.json"));
    return j.at("inputs_recorded").at("triax").get<std::uint64_t>() + j.at("inputs_recorded").at("nav").get<std::uint64_t>();
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace auvgrav::test

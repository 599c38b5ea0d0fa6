// Scenario file reader (io::parse_scenario_file: the scenario and its `process:` section) on arbitrary
// text. Checks: only io::ScenarioError escapes, naming the file; and a scenario that loads round-trips:
// write_resolved_scenario → parse → write gives the same text (the writer documents an identical Scenario).

#include "auvgrav/io/config/scenario_file.hpp"
#include "fuzz_support.hpp"

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string name = (fuzz::scratch_dir() / "scenario.yaml").string();
  const std::string text(reinterpret_cast<const char*>(data), size);
  auvgrav::io::ScenarioFile file;
  try {
    file = auvgrav::io::parse_scenario_file(text, name);
  } catch (const auvgrav::io::ScenarioError& e) {
    fuzz::note(e.what());
    fuzz::check(std::string(e.what()).find(name) != std::string::npos,
                std::string("scenario: error without the file: ") + e.what());
    return 0;
  }
  std::ostringstream first;
  auvgrav::io::write_resolved_scenario(file, first);
  std::ostringstream second;
  try {
    auvgrav::io::write_resolved_scenario(auvgrav::io::parse_scenario_file(first.str(), name), second);
  } catch (const auvgrav::io::ScenarioError& e) {
    fuzz::note(e.what());
    fuzz::fail(std::string("scenario: the resolved scenario does not load: ") + e.what() + "\n" + first.str());
  }
  fuzz::check(second.str() == first.str(), "scenario: write → parse → write differs:\n" + first.str() + "\n---\n" + second.str());
  return 0;
}

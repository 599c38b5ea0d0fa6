// Processing configuration reader (io::load_process_config, the strict YAML layer) on arbitrary text.
// Checks: only io::ScenarioError escapes (file, line and key; its text names the file); and a configuration
// that loads round-trips: write_process_config → load → write gives the same text (the writer documents that
// it reads back to the same configuration).

#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/io/config/scenario_file.hpp"
#include "fuzz_support.hpp"

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string path = fuzz::write_file("process.yaml", data, size);
  auvgrav::io::ProcessConfig cfg;
  try {
    cfg = auvgrav::io::load_process_config(path);
  } catch (const auvgrav::io::ScenarioError& e) {
    fuzz::note(e.what());
    fuzz::check(e.file() == path && std::string(e.what()).find(path) != std::string::npos,
                std::string("process config: error without the file: ") + e.what());
    return 0;
  }
  std::ostringstream first;
  auvgrav::io::write_process_config(cfg, first);
  const std::string text = first.str();
  const std::string again = fuzz::write_file("process.written.yaml", reinterpret_cast<const std::uint8_t*>(text.data()),
                                             text.size());
  std::ostringstream second;
  try {
    auvgrav::io::write_process_config(auvgrav::io::load_process_config(again), second);
  } catch (const auvgrav::io::ScenarioError& e) {
    fuzz::note(e.what());
    fuzz::fail(std::string("process config: the written configuration does not load: ") + e.what() + "\n" + text);
  }
  fuzz::check(second.str() == text, "process config: write → load → write differs:\n" + text + "\n---\n" + second.str());
  return 0;
}

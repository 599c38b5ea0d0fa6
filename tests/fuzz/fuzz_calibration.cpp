// Calibration JSON reader (io::read_calibration) on arbitrary bytes. Checks: only io::CalibrationFileError
// escapes, with the file name; and a calibration that reads round-trips: write → read → write gives the same
// text (numbers are written with round-trip precision).

#include "auvgrav/io/formats/calibration_file.hpp"
#include "fuzz_support.hpp"

#include <optional>
#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  const std::string name = "fuzz-calibration.json";
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::optional<auvgrav::drift::CalibrationModel> model;
  try {
    model.emplace(auvgrav::io::read_calibration(in, name));
  } catch (const auvgrav::io::CalibrationFileError& e) {
    fuzz::note(e.what());
    fuzz::check(e.file() == name && fuzz::starts_with(e.what(), name + ": "),
                std::string("calibration: error without the file: ") + e.what());
    return 0;
  }
  std::ostringstream first;
  auvgrav::io::write_calibration(*model, first);
  std::ostringstream second;
  try {
    std::istringstream again(first.str());
    auvgrav::io::write_calibration(auvgrav::io::read_calibration(again, name), second);
  } catch (const auvgrav::io::CalibrationFileError& e) {
    fuzz::note(e.what());
    fuzz::fail(std::string("calibration: the written file does not read: ") + e.what() + "\n" + first.str());
  }
  fuzz::check(second.str() == first.str(), "calibration: write → read → write differs:\n" + first.str() + "\n---\n" + second.str());
  return 0;
}

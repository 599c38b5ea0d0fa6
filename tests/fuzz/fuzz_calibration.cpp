// Calibration JSON reader (io::read_calibration) on arbitrary bytes. Checks: only io::CalibrationFileError
// escapes, with the file name; and a calibration that reads round-trips: write → read → write gives the same
// document, numbers equal to 1e-15 relative. (Numbers are written with round-trip precision, but the
// file's units are not SI's: a value is multiplied by 1e5 on the way out and divided on the way in, which
// can move its last bit, and a sigma is the root of the covariance's diagonal: found by fuzzing.)

#include "auvgrav/io/formats/calibration_file.hpp"
#include "fuzz_support.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace {

// The same JSON document, numbers equal to a relative 1e-15 (a few ulp).
bool same_document(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return x == y || std::abs(x - y) <= 1e-15 * std::max(std::abs(x), std::abs(y));
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !same_document(it.value(), b.at(it.key()))) return false;
    return true;
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_document(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

}  // namespace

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
  fuzz::check(same_document(nlohmann::json::parse(first.str()), nlohmann::json::parse(second.str())),
              "calibration: write → read → write differs:\n" + first.str() + "\n---\n" + second.str());
  return 0;
}

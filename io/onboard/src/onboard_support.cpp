// Private parts of the onboard node (onboard_support.hpp).
#include "onboard_support.hpp"

#include "auvgrav/io/formats/calibration_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace auvgrav::io::onboard {

void add_summary_field(const std::string& out, const std::string& key, const nlohmann::json& value) {
  const std::string path = (std::filesystem::path(out) / "summary.json").string();
  nlohmann::json j;
  {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read '" + path + "'");
    in >> j;
  }
  j[key] = value;
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
}

std::string config_fingerprint(const ProcessConfig& cfg, const drift::CalibrationModel& cal, const std::string& extra) {
  std::ostringstream text;
  text << "auvgrav live causal\n";
  write_process_config(cfg, text);
  text << "\n";
  if (cal.is_none()) {
    text << "calibration: none\n";
  } else {
    write_calibration(cal, text);
  }
  if (cfg.engine.sensor_correction) {  // --tumble: the correction applied to every sample
    char b[64];
    text << "tumble:";
    for (double v : cfg.engine.sensor_alignment) text << " " << (std::snprintf(b, sizeof b, "%.17g", v), b);
    for (int i = 0; i < 3; ++i)
      text << " " << (std::snprintf(b, sizeof b, "%.17g %.17g", cfg.engine.sensor_bias_mps2[i],
                                    cfg.engine.sensor_thermal_mps2_per_K[i]), b);
    text << " " << (std::snprintf(b, sizeof b, "%.17g %.17g", cfg.engine.sensor_t_ref_degC, cfg.engine.horizontal_bias_mps2), b)
         << "\n";
  }
  text << extra;
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text.str()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string ties_fingerprint_text(const std::string& ties_file, double tie_b1_change_mgal_per_day) {
  if (ties_file.empty()) return "";
  std::ifstream in(ties_file, std::ios::binary);
  std::ostringstream t;
  t << "ties:\n" << in.rdbuf() << "\ntie_b1_change_mgal_per_day: " << tie_b1_change_mgal_per_day << "\n";
  return t.str();
}

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (!ok) throw std::runtime_error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  const int dfd = ::open(path.parent_path().empty() ? "." : path.parent_path().c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--resume: no checkpoint '" + path.string() + "' (nothing to resume)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error("--resume: '" + path.string() + "' is not valid JSON: " + e.what());
  }
  const auto need = [&](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw std::runtime_error("--resume: '" + path.string() + "': no key '" + key + "'");
    return o.at(key);
  };
  try {
    if (need(j, "format").get<std::string>() != kCheckpointFormat || need(j, "version").get<int>() != kCheckpointVersion)
      throw std::runtime_error("--resume: '" + path.string() + "': not a version " + std::to_string(kCheckpointVersion) +
                               " " + kCheckpointFormat);
    Checkpoint c;
    c.recording = need(j, "recording").get<std::string>();
    c.fingerprint = need(j, "config_fingerprint").get<std::string>();
    c.triax = need(need(j, "inputs_recorded"), "triax").get<std::uint64_t>();
    c.nav = need(need(j, "inputs_recorded"), "nav").get<std::uint64_t>();
    c.last_id = need(j, "recording_last_id").get<std::int64_t>();
    c.outputs = need(j, "outputs").get<std::uint64_t>();
    const auto& w = need(j, "tracks");
    const auto pos = [&](const char* k) {
      const auto& o = need(w, k);
      return TrackFilePosition{need(o, "bytes").get<std::uint64_t>(), need(o, "points").get<std::uint64_t>()};
    };
    c.tracks = {pos("csv"), pos("geojson"), pos("m77t")};
    c.clean = need(j, "clean").get<bool>();
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("--resume: '" + path.string() + "': " + e.what());
  }
}

}  // namespace auvgrav::io::onboard

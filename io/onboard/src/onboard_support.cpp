// Private parts of the onboard node (onboard_support.hpp).
#include "onboard_support.hpp"

#include "auvgrav/io/formats/calibration_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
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
  // Without ties the calibration is still carried from the bench with the b1 change (make_ties).
  if (ties_file.empty()) return "ties: none\ntie_b1_change_mgal_per_day: " + std::to_string(tie_b1_change_mgal_per_day) + "\n";
  std::ifstream in(ties_file, std::ios::binary);
  std::ostringstream t;
  t << "ties:\n" << in.rdbuf() << "\ntie_b1_change_mgal_per_day: " << tie_b1_change_mgal_per_day << "\n";
  return t.str();
}

void write_atomically(const std::filesystem::path& path, const std::string& text, bool durable) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  if (durable) ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (!ok) throw std::runtime_error("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  if (!durable) return;
  const int dfd = ::open(path.parent_path().empty() ? "." : path.parent_path().c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void fsync_path(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return;
    throw std::runtime_error("cannot open '" + path.string() + "' to sync it: " + std::strerror(errno));
  }
  const bool ok = ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot sync '" + path.string() + "': " + std::strerror(err));
}

CheckpointWriter::CheckpointWriter(std::filesystem::path checkpoint, std::vector<std::filesystem::path> durable_files,
                                   bool durable)
    : path_(std::move(checkpoint)), files_(std::move(durable_files)), durable_(durable), worker_([this] { run(); }) {}

CheckpointWriter::~CheckpointWriter() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void CheckpointWriter::submit(std::string text) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (error_) std::rethrow_exception(error_);
    if (pending_) ++superseded_;
    pending_ = std::move(text);
  }
  cv_.notify_all();
}

void CheckpointWriter::drain() {
  std::unique_lock<std::mutex> lock(m_);
  idle_cv_.wait(lock, [this] { return (!pending_ && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
}

std::uint64_t CheckpointWriter::written() const {
  std::lock_guard<std::mutex> lock(m_);
  return written_;
}
std::uint64_t CheckpointWriter::superseded() const {
  std::lock_guard<std::mutex> lock(m_);
  return superseded_;
}
double CheckpointWriter::total_s() const {
  std::lock_guard<std::mutex> lock(m_);
  return total_s_;
}
double CheckpointWriter::max_s() const {
  std::lock_guard<std::mutex> lock(m_);
  return max_s_;
}

void CheckpointWriter::run() {
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || (pending_ && !error_); });
    if (!pending_ || error_) return;  // stop_ with nothing (more) to write
    std::string text = std::move(*pending_);
    pending_.reset();
    busy_ = true;
    lock.unlock();
    const auto t0 = std::chrono::steady_clock::now();
    std::exception_ptr failed;
    try {
      if (durable_) {
        for (const auto& f : files_) fsync_path(f);
      }
      write_atomically(path_, text, durable_);
    } catch (...) {
      failed = std::current_exception();
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    lock.lock();
    busy_ = false;
    if (failed) {
      error_ = failed;
    } else {
      ++written_;
      total_s_ += dt;
      max_s_ = std::max(max_s_, dt);
    }
    idle_cv_.notify_all();
  }
}

namespace {

// A checked view of checkpoint.json: each accessor names the file and the dotted field when it fails.
class Fields {
 public:
  Fields(const std::filesystem::path& path, const nlohmann::json& root) : path_(path.string()), root_(root) {}
  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw std::runtime_error("--resume: '" + path_ + "': field '" + field + "': " + why);
  }
  const nlohmann::json& at(const std::string& field) const {
    const nlohmann::json* j = &root_;
    std::string seen;
    std::size_t from = 0;
    for (;;) {
      const std::size_t dot = field.find('.', from);
      const std::string key = field.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
      if (!j->is_object()) fail(seen, "must be an object (got " + std::string(j->type_name()) + ")");
      seen += (seen.empty() ? "" : ".") + key;
      if (!j->contains(key)) {
        throw std::runtime_error("--resume: '" + path_ + "': no key '" + seen + "' (field missing)");
      }
      j = &j->at(key);
      if (dot == std::string::npos) return *j;
      from = dot + 1;
    }
  }
  std::string text(const std::string& field) const {
    const auto& j = at(field);
    if (!j.is_string()) fail(field, "must be a string (got " + std::string(j.type_name()) + " " + j.dump() + ")");
    return j.get<std::string>();
  }
  bool boolean(const std::string& field) const {
    const auto& j = at(field);
    if (!j.is_boolean()) fail(field, "must be true or false (got " + std::string(j.type_name()) + " " + j.dump() + ")");
    return j.get<bool>();
  }
  /// An integer in [0, INT64_MAX] (a count, an id, a byte offset or a UTC ns time stamp).
  std::uint64_t count(const std::string& field) const {
    const auto& j = at(field);
    if (!j.is_number_unsigned() ||
        j.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      fail(field, "must be an integer >= 0 (got " + j.dump() + ")");
    }
    return j.get<std::uint64_t>();
  }
  std::int64_t ns(const std::string& field) const { return static_cast<std::int64_t>(count(field)); }

 private:
  std::string path_;
  const nlohmann::json& root_;
};

}  // namespace

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--resume: no checkpoint '" + path.string() + "' (nothing to resume)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error("--resume: '" + path.string() + "' is not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error("--resume: '" + path.string() + "': not a JSON object");
  const Fields f(path, j);
  if (f.text("format") != kCheckpointFormat) f.fail("format", std::string("must be \"") + kCheckpointFormat + "\"");
  if (f.count("version") != static_cast<std::uint64_t>(kCheckpointVersion)) {
    f.fail("version", "must be " + std::to_string(kCheckpointVersion) + " (a checkpoint of another auvgrav version)");
  }
  Checkpoint c;
  const auto& rec = f.at("recording");
  if (rec.is_string()) {
    c.recording = rec.get<std::string>();
    const std::filesystem::path r(c.recording);
    if (c.recording.empty()) f.fail("recording", "empty");
    if (r.is_absolute() || r.has_root_name() || r.has_root_directory()) {
      f.fail("recording", "'" + c.recording + "' is an absolute path: it must be relative to the output folder");
    }
    for (const auto& part : r) {
      if (part == "..") f.fail("recording", "'" + c.recording + "' leaves the output folder ('..')");
    }
  } else if (!rec.is_null()) {
    f.fail("recording", "must be a path relative to the output folder, or null (got " + rec.dump() + ")");
  }
  c.fingerprint = f.text("config_fingerprint");
  if (c.fingerprint.size() != 16 || c.fingerprint.find_first_not_of("0123456789abcdef") != std::string::npos) {
    f.fail("config_fingerprint", "must be 16 lower-case hex digits (got \"" + c.fingerprint + "\")");
  }
  c.triax = f.count("inputs_recorded.triax");
  c.nav = f.count("inputs_recorded.nav");
  c.last_id = f.ns("recording_last_id");
  if (c.last_id > 0 && static_cast<std::uint64_t>(c.last_id) < c.triax + c.nav) {
    f.fail("recording_last_id", std::to_string(c.last_id) + " is less than the inputs recorded (" +
                                    std::to_string(c.triax + c.nav) + ")");
  }
  c.recording_start_ns = f.ns("recording_start_ns");
  if ((c.last_id == 0) != (c.recording_start_ns == 0)) {
    f.fail("recording_start_ns", "must be 0 exactly when recording_last_id is 0");
  }
  c.last_t_triax_ns = f.ns("last_t_ns.triax");
  c.last_t_nav_ns = f.ns("last_t_ns.nav");
  if ((c.triax == 0) != (c.last_t_triax_ns == 0)) f.fail("last_t_ns.triax", "must be 0 exactly when no triax is recorded");
  if ((c.nav == 0) != (c.last_t_nav_ns == 0)) f.fail("last_t_ns.nav", "must be 0 exactly when no nav is recorded");
  c.outputs = f.count("outputs");
  c.last_output_t_ns = f.ns("last_output_t_ns");
  const auto pos = [&](const std::string& k) {
    const TrackFilePosition p{f.count("tracks." + k + ".bytes"), f.count("tracks." + k + ".points")};
    if (p.points > c.outputs) {
      f.fail("tracks." + k + ".points", std::to_string(p.points) + " is more than the outputs (" +
                                            std::to_string(c.outputs) + ")");
    }
    if (p.points > 0 && p.bytes == 0) f.fail("tracks." + k + ".bytes", "0 with points in the file");
    return p;
  };
  c.tracks = {pos("csv"), pos("geojson"), pos("m77t")};
  c.clean = f.boolean("clean");
  return c;
}

std::string recording_relative_to_out(const std::filesystem::path& out_dir, const std::filesystem::path& recording) {
  const auto out = std::filesystem::weakly_canonical(std::filesystem::absolute(out_dir));
  const auto rec = std::filesystem::weakly_canonical(std::filesystem::absolute(recording));
  const auto rel = rec.lexically_relative(out);
  if (rel.empty() || rel == ".") return "";
  for (const auto& part : rel) {
    if (part == "..") return "";
  }
  return rel.generic_string();
}

}  // namespace auvgrav::io::onboard

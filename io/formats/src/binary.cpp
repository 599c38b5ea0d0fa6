#include "auvgrav/io/formats/binary.hpp"

#include "auvgrav/models/time.hpp"
#include "file_order.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace auvgrav::io {
namespace {

constexpr std::size_t kWriteBufSize = std::size_t{1} << 20;
constexpr std::size_t kRecordsPerRead = 16384;

// --- explicit little-endian encoding, independent of the host's byte order and struct layout -------------

inline void put_u16(unsigned char* p, std::uint16_t v) {
  p[0] = static_cast<unsigned char>(v & 0xFFu);
  p[1] = static_cast<unsigned char>(v >> 8);
}
inline void put_u32(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>((v >> (8 * i)) & 0xFFu);
}
inline void put_u64(unsigned char* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>((v >> (8 * i)) & 0xFFu);
}
inline void put_i64(unsigned char* p, std::int64_t v) { put_u64(p, static_cast<std::uint64_t>(v)); }
inline void put_f64(unsigned char* p, double v) {
  std::uint64_t u;
  static_assert(sizeof u == sizeof v, "binary64 expected");
  std::memcpy(&u, &v, sizeof u);
  put_u64(p, u);
}

inline std::uint16_t get_u16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
inline std::uint64_t get_u64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
inline std::int64_t get_i64(const unsigned char* p) { return static_cast<std::int64_t>(get_u64(p)); }
inline double get_f64(const unsigned char* p) {
  const std::uint64_t u = get_u64(p);
  double v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

const char* type_name(BinaryRecordType t) { return t == BinaryRecordType::kTriax ? "triax" : "nav"; }
std::size_t record_size(BinaryRecordType t) {
  return t == BinaryRecordType::kTriax ? kBinaryTriaxRecordSize : kBinaryNavRecordSize;
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr open_read(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    throw std::runtime_error("cannot open '" + path + "' for reading: " + std::generic_category().message(errno));
  }
  return f;
}

// Reads and checks the header; returns false for an empty file (no header, no records).
bool check_header(std::FILE* f, const std::string& path, BinaryRecordType want) {
  unsigned char h[kBinaryHeaderSize];
  const std::size_t n = std::fread(h, 1, sizeof h, f);
  if (n == 0 && !std::ferror(f)) return false;
  if (n < kBinaryMagic.size() || std::memcmp(h, kBinaryMagic.data(), kBinaryMagic.size()) != 0) {
    throw std::runtime_error("'" + path + "': not an auvgrav binary file (no " + std::string(kBinaryMagic) +
                             " magic)");
  }
  if (n < sizeof h) throw std::runtime_error("'" + path + "': binary header truncated (" + std::to_string(n) + " of 16 bytes)");
  if (h[8] != static_cast<unsigned char>(BinaryRecordType::kTriax) &&
      h[8] != static_cast<unsigned char>(BinaryRecordType::kNav)) {
    throw std::runtime_error("'" + path + "': unknown binary record type " + std::to_string(h[8]));
  }
  const auto type = static_cast<BinaryRecordType>(h[8]);
  if (type != want) {
    throw std::runtime_error("'" + path + "': holds " + type_name(type) + " records, expected " + type_name(want));
  }
  if (h[9] != kBinaryVersion) {
    throw std::runtime_error("'" + path + "': binary format version " + std::to_string(h[9]) +
                             " not supported (this build reads version " + std::to_string(kBinaryVersion) + ")");
  }
  const std::uint16_t rs = get_u16(h + 10);
  if (rs != record_size(want)) {
    throw std::runtime_error("'" + path + "': record size " + std::to_string(rs) + " bytes, expected " +
                             std::to_string(record_size(want)) + " for " + type_name(want) + " version 1");
  }
  return true;
}

// The files of one binary stream: fixed-size records out of one buffer, truncation and overlap checks.
class BinaryStream {
 public:
  BinaryStream(BinaryRecordType type, std::vector<std::string> paths)
      : type_(type), rec_(record_size(type)), paths_(std::move(paths)), buf_(new unsigned char[rec_ * kRecordsPerRead]) {
    if (paths_.empty()) throw std::invalid_argument(std::string(type_name(type_)) + " input: no files given");
    for (const auto& p : paths_) {
      FilePtr f = open_read(p);
      check_header(f.get(), p, type_);
    }
  }

  /// The next complete record, or nullptr at the end of all files.
  const unsigned char* next_record() {
    for (;;) {
      if (!file_ && !open_next()) return nullptr;
      if (end_ - begin_ >= rec_) {
        const unsigned char* r = buf_.get() + begin_;
        begin_ += rec_;
        ++record_no_;
        ++stats_.lines_read;
        return r;
      }
      if (!eof_) {
        fill();
        continue;
      }
      if (end_ > begin_) {  // a partial record at the end of the file
        ++record_no_;
        ++stats_.lines_read;
        bad(BadLine::kTruncatedRecord,
            "file ends inside a record (" + std::to_string(end_ - begin_) + " of " + std::to_string(rec_) + " bytes)");
        begin_ = end_;
      }
      finish_file();
    }
  }

  void bad(BadLine r, const std::string& detail) {
    if (stats_.messages.size() < ReaderStats::kMaxMessages) {
      const std::uint64_t byte = kBinaryHeaderSize + (record_no_ - 1) * rec_;
      stats_.add_bad(r, paths_[file_index_] + ":record " + std::to_string(record_no_) + " (byte " + std::to_string(byte) + ")",
                     detail);
    } else {
      ++stats_.bad[static_cast<std::size_t>(r)];
    }
  }

  void accept(std::int64_t t_ns) {
    if (first_in_file_) {
      first_in_file_ = false;
      detail::check_file_order(type_name(type_), have_prev_, prev_last_t_, prev_path_, t_ns, paths_[file_index_],
                               "record " + std::to_string(record_no_));
    }
    last_t_ = t_ns;
    ++samples_in_file_;
    ++stats_.samples;
  }

  const ReaderStats& stats() const { return stats_; }

 private:
  bool open_next() {
    const std::size_t next = started_ ? file_index_ + 1 : 0;
    if (next >= paths_.size()) return false;
    started_ = true;
    file_index_ = next;
    file_ = open_read(paths_[file_index_]);
    ++stats_.files_opened;
    begin_ = end_ = 0;
    record_no_ = 0;
    samples_in_file_ = 0;
    first_in_file_ = true;
    eof_ = !check_header(file_.get(), paths_[file_index_], type_);
    return true;
  }
  void fill() {
    if (begin_ > 0) {
      std::memmove(buf_.get(), buf_.get() + begin_, end_ - begin_);
      end_ -= begin_;
      begin_ = 0;
    }
    const std::size_t cap = rec_ * kRecordsPerRead;
    const std::size_t n = std::fread(buf_.get() + end_, 1, cap - end_, file_.get());
    end_ += n;
    if (n == 0) {
      if (std::ferror(file_.get())) throw std::runtime_error("read error on '" + paths_[file_index_] + "'");
      eof_ = true;
    }
  }
  void finish_file() {
    if (samples_in_file_ > 0) {
      have_prev_ = true;
      prev_last_t_ = last_t_;
      prev_path_ = paths_[file_index_];
    }
    file_.reset();
  }

  BinaryRecordType type_;
  std::size_t rec_;
  std::vector<std::string> paths_;
  std::unique_ptr<unsigned char[]> buf_;
  FilePtr file_;
  std::size_t file_index_ = 0;
  bool started_ = false;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
  std::uint64_t record_no_ = 0;
  bool first_in_file_ = true;
  std::uint64_t samples_in_file_ = 0;
  std::int64_t last_t_ = 0;
  bool have_prev_ = false;
  std::int64_t prev_last_t_ = 0;
  std::string prev_path_;
  ReaderStats stats_;
};

// Returns the name of the first non-finite field, or nullptr.
const char* first_non_finite(const double* v, const char* const* names, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return names[i];
  return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// BinaryWriter

BinaryWriter::BinaryWriter(const std::string& path, BinaryRecordType type)
    : path_(path), type_(type), buf_(new unsigned char[kWriteBufSize]) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    throw std::runtime_error("cannot open '" + path + "' for writing: " + std::generic_category().message(errno));
  }
  unsigned char* h = buf_.get();
  std::memcpy(h, kBinaryMagic.data(), kBinaryMagic.size());
  h[8] = static_cast<unsigned char>(type);
  h[9] = kBinaryVersion;
  put_u16(h + 10, static_cast<std::uint16_t>(record_size(type)));
  put_u32(h + 12, 0);
  len_ = kBinaryHeaderSize;
}

BinaryWriter::~BinaryWriter() {
  try {
    close();
  } catch (...) {
  }
}

void BinaryWriter::flush_if_full(std::size_t need) {
  if (len_ + need <= kWriteBufSize) return;
  if (std::fwrite(buf_.get(), 1, len_, file_) != len_) throw std::runtime_error("write error on '" + path_ + "'");
  len_ = 0;
}

void BinaryWriter::write(const TriaxSample& s) {
  if (type_ != BinaryRecordType::kTriax) throw std::logic_error("BinaryWriter '" + path_ + "': triax sample written to a nav file");
  if (!file_) throw std::logic_error("BinaryWriter '" + path_ + "': write after close");
  flush_if_full(kBinaryTriaxRecordSize);
  unsigned char* p = buf_.get() + len_;
  put_i64(p, s.t_ns);
  put_f64(p + 8, s.ax_mps2);
  put_f64(p + 16, s.ay_mps2);
  put_f64(p + 24, s.az_mps2);
  put_f64(p + 32, s.v_mps2);
  put_f64(p + 40, s.temp_degC);
  put_u32(p + 48, s.seq);
  put_u32(p + 52, s.status);
  len_ += kBinaryTriaxRecordSize;
}

void BinaryWriter::write(const NavSample& s) {
  if (type_ != BinaryRecordType::kNav) throw std::logic_error("BinaryWriter '" + path_ + "': nav sample written to a triax file");
  if (!file_) throw std::logic_error("BinaryWriter '" + path_ + "': write after close");
  flush_if_full(kBinaryNavRecordSize);
  unsigned char* p = buf_.get() + len_;
  put_i64(p, s.t_ns);
  put_f64(p + 8, s.lat_deg);
  put_f64(p + 16, s.lon_deg);
  put_f64(p + 24, s.depth_m);
  put_f64(p + 32, s.v_east_mps);
  put_f64(p + 40, s.v_north_mps);
  put_f64(p + 48, s.v_up_mps);
  put_f64(p + 56, s.heading_deg);
  put_f64(p + 64, s.pitch_deg);
  put_f64(p + 72, s.roll_deg);
  put_u32(p + 80, s.quality);
  len_ += kBinaryNavRecordSize;
}

void BinaryWriter::close() {
  if (!file_) return;
  const bool ok = std::fwrite(buf_.get(), 1, len_, file_) == len_;
  len_ = 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw std::runtime_error("write error on '" + path_ + "'");
}

// ---------------------------------------------------------------------------------------------------------
// Readers

struct BinaryTriaxReader::Impl {
  explicit Impl(std::vector<std::string> paths) : s(BinaryRecordType::kTriax, std::move(paths)) {}
  BinaryStream s;
};

BinaryTriaxReader::BinaryTriaxReader(std::vector<std::string> paths)
    : impl_(std::make_unique<Impl>(std::move(paths))) {}
BinaryTriaxReader::~BinaryTriaxReader() = default;

bool BinaryTriaxReader::next(TriaxSample& out) {
  static const char* const kNames[] = {"ax_mps2", "ay_mps2", "az_mps2", "v_mps2", "temp_degC"};
  BinaryStream& s = impl_->s;
  while (const unsigned char* p = s.next_record()) {
    TriaxSample x;
    x.t_ns = get_i64(p);
    const double v[5] = {get_f64(p + 8), get_f64(p + 16), get_f64(p + 24), get_f64(p + 32), get_f64(p + 40)};
    if (const char* bad = first_non_finite(v, kNames, 5)) {
      s.bad(BadLine::kNonFinite, std::string("non-finite ") + bad);
      continue;
    }
    x.ax_mps2 = v[0];
    x.ay_mps2 = v[1];
    x.az_mps2 = v[2];
    x.v_mps2 = v[3];
    x.temp_degC = v[4];
    x.seq = get_u32(p + 48);
    x.status = get_u32(p + 52);
    s.accept(x.t_ns);
    out = x;
    return true;
  }
  return false;
}

const ReaderStats& BinaryTriaxReader::stats() const { return impl_->s.stats(); }

struct BinaryNavReader::Impl {
  explicit Impl(std::vector<std::string> paths) : s(BinaryRecordType::kNav, std::move(paths)) {}
  BinaryStream s;
};

BinaryNavReader::BinaryNavReader(std::vector<std::string> paths) : impl_(std::make_unique<Impl>(std::move(paths))) {}
BinaryNavReader::~BinaryNavReader() = default;

bool BinaryNavReader::next(NavSample& out) {
  static const char* const kNames[] = {"lat_deg",  "lon_deg",     "depth_m",   "v_east_mps", "v_north_mps",
                                       "v_up_mps", "heading_deg", "pitch_deg", "roll_deg"};
  BinaryStream& s = impl_->s;
  while (const unsigned char* p = s.next_record()) {
    NavSample x;
    x.t_ns = get_i64(p);
    double v[9];
    for (int i = 0; i < 9; ++i) v[i] = get_f64(p + 8 + 8 * i);
    if (const char* bad = first_non_finite(v, kNames, 9)) {
      s.bad(BadLine::kNonFinite, std::string("non-finite ") + bad);
      continue;
    }
    x.lat_deg = v[0];
    x.lon_deg = v[1];
    x.depth_m = v[2];
    x.v_east_mps = v[3];
    x.v_north_mps = v[4];
    x.v_up_mps = v[5];
    x.heading_deg = v[6];
    x.pitch_deg = v[7];
    x.roll_deg = v[8];
    x.quality = get_u32(p + 80);
    s.accept(x.t_ns);
    out = x;
    return true;
  }
  return false;
}

const ReaderStats& BinaryNavReader::stats() const { return impl_->s.stats(); }

// ---------------------------------------------------------------------------------------------------------
// Factories

bool is_binary_file(const std::string& path) {
  FilePtr f = open_read(path);
  char m[8];
  const std::size_t n = std::fread(m, 1, sizeof m, f.get());
  return n == kBinaryMagic.size() && std::memcmp(m, kBinaryMagic.data(), n) == 0;
}

namespace {
bool all_binary(const char* kind, const std::vector<std::string>& paths) {
  if (paths.empty()) throw std::invalid_argument(std::string(kind) + " input: no files given");
  const bool first = is_binary_file(paths[0]);
  for (std::size_t i = 1; i < paths.size(); ++i) {
    if (is_binary_file(paths[i]) != first) {
      throw std::runtime_error(std::string(kind) + " input mixes binary and CSV files: '" + paths[0] + "' is " +
                               (first ? "binary" : "CSV") + ", '" + paths[i] + "' is " + (first ? "CSV" : "binary"));
    }
  }
  return first;
}
}  // namespace

std::unique_ptr<TriaxSource> open_triax(const std::vector<std::string>& paths, const ColumnMap& map) {
  if (all_binary("triax", paths)) return std::make_unique<BinaryTriaxReader>(paths);
  return std::make_unique<TriaxReader>(paths, map);
}

std::unique_ptr<NavSource> open_nav(const std::vector<std::string>& paths, const ColumnMap& map) {
  if (all_binary("nav", paths)) return std::make_unique<BinaryNavReader>(paths);
  return std::make_unique<NavReader>(paths, map);
}

}  // namespace auvgrav::io

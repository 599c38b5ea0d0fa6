#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/io/formats/input_profile.hpp"

#include "auvgrav/models/conventions.hpp"
#include "auvgrav/models/time.hpp"
#include "csv_fast_paths.hpp"
#include "file_order.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace auvgrav::io {

// ---------------------------------------------------------------------------------------------------------
// ReaderStats

#ifndef AUVGRAV_CSV_STREAM_ONLY
const char* to_string(BadLine reason) {
  switch (reason) {
    case BadLine::kFieldCount: return "field_count";
    case BadLine::kNotANumber: return "not_a_number";
    case BadLine::kTrailingText: return "trailing_text";
    case BadLine::kNonFinite: return "non_finite";
    case BadLine::kBadTime: return "bad_time";
    case BadLine::kLineTooLong: return "line_too_long";
    case BadLine::kTruncatedRecord: return "truncated_record";
    case BadLine::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

std::uint64_t ReaderStats::bad_total() const {
  std::uint64_t n = 0;
  for (const auto c : bad) n += c;
  return n;
}

void ReaderStats::add_bad(BadLine r, std::string_view where, std::string_view detail) {
  ++bad[static_cast<std::size_t>(r)];
  if (messages.size() < kMaxMessages) {
    std::string m;
    m.reserve(where.size() + detail.size() + 2);
    m.append(where).append(": ").append(detail);
    messages.push_back(std::move(m));
  }
}
#endif  // AUVGRAV_CSV_STREAM_ONLY

namespace {

constexpr std::size_t kBufSize = std::size_t{1} << 20;
constexpr std::size_t kPad = 16;        // readable bytes after the buffer, for 16-byte loads at a line's end
constexpr std::size_t kMaxQuoted = 60;  // longest field text quoted in a message

std::string quoted(std::string_view s) {
  std::string q = "'";
  if (s.size() > kMaxQuoted) {
    q.append(s.substr(0, kMaxQuoted)).append("…");
  } else {
    q.append(s);
  }
  q += '\'';
  return q;
}

// ---------------------------------------------------------------------------------------------------------
// Time parsing

using detail::DateCache;

inline bool digit2(const char* p, int& v) {
  const unsigned a = static_cast<unsigned>(p[0] - '0');
  const unsigned b = static_cast<unsigned>(p[1] - '0');
  if (a > 9 || b > 9) return false;
  v = static_cast<int>(a * 10 + b);
  return true;
}

bool is_leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// Fast path for "YYYY-MM-DD(T| )hh:mm:ss[.f{1,9}][Z]". Accepts only what models::parse_iso8601_utc_ns accepts,
// with the same value; returns false for anything else (the caller then asks that function, which either
// accepts the text — offsets, say — or explains why not).
bool fast_iso(std::string_view s, DateCache& cache, std::int64_t& t_ns) {
  if (s.size() < 19) return false;
  const char* p = s.data();
  if (p[4] != '-' || p[7] != '-' || (p[10] != 'T' && p[10] != ' ') || p[13] != ':' || p[16] != ':') return false;
  std::int64_t day_s;
  if (cache.valid && std::memcmp(p, cache.date, 10) == 0) {
    day_s = cache.day_s;
  } else {
    int y1, y2, mo, d;
    if (!digit2(p, y1) || !digit2(p + 2, y2) || !digit2(p + 5, mo) || !digit2(p + 8, d)) return false;
    const int y = y1 * 100 + y2;
    static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (mo < 1 || mo > 12 || d < 1) return false;
    const int dim = (mo == 2 && is_leap(y)) ? 29 : kDays[mo - 1];
    if (d > dim) return false;
    day_s = models::days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d)) * 86400;
    std::memcpy(cache.date, p, 10);
    cache.day_s = day_s;
    cache.valid = true;
  }
  int hh, mm, ss;
  if (!digit2(p + 11, hh) || !digit2(p + 14, mm) || !digit2(p + 17, ss)) return false;
  if (hh > 23 || mm > 59 || ss > 59) return false;
  std::size_t pos = 19;
  std::int64_t frac = 0;
  if (pos < s.size() && p[pos] == '.') {
    ++pos;
    const std::size_t start = pos;
    while (pos < s.size() && static_cast<unsigned>(p[pos] - '0') <= 9) {
      // At most 9 digits are accumulated (a 19th would overflow int64); more are refused below.
      if (pos - start < 9) frac = frac * 10 + (p[pos] - '0');
      ++pos;
    }
    const std::size_t n = pos - start;
    if (n == 0 || n > 9) return false;  // models::parse_iso8601_utc_ns explains (more than 9 digits)
    static constexpr std::int64_t kScale[] = {1, 100'000'000, 10'000'000, 1'000'000, 100'000, 10'000,
                                              1'000, 100, 10, 1};
    frac *= kScale[n];
  }
  if (pos < s.size() && p[pos] == 'Z') ++pos;
  if (pos != s.size()) return false;
  const std::int64_t secs = day_s + hh * 3600 + mm * 60 + ss;
  constexpr std::int64_t kMaxSecs = INT64_MAX / kNsPerSecond - 1;  // as models::parse_iso8601_utc_ns
  if (secs > kMaxSecs || secs < -kMaxSecs) return false;
  t_ns = secs * kNsPerSecond + frac;
  return true;
}

// Unix seconds: [+|-]digits[.digits] exactly to the ns (further digits round half away from zero);
// exponent forms ("1.7e9") through a double (then only ~0.4 µs exact in this era).
bool parse_unix_seconds(std::string_view s, std::int64_t& t_ns) {
  const char* p = s.data();
  const char* e = p + s.size();
  bool neg = false;
  if (p != e && (*p == '+' || *p == '-')) {
    neg = *p == '-';
    ++p;
  }
  if (p == e) return false;
  constexpr std::int64_t kMaxSecs = INT64_MAX / kNsPerSecond - 1;
  std::int64_t secs = 0;
  const char* q = p;
  while (q != e && static_cast<unsigned>(*q - '0') <= 9) {
    secs = secs * 10 + (*q - '0');
    if (secs > kMaxSecs) return false;
    ++q;
  }
  const bool int_digits = q != p;
  std::int64_t frac = 0;
  bool frac_digits = false;
  if (q != e && *q == '.') {
    ++q;
    std::int64_t scale = 100'000'000;
    int n = 0;
    while (q != e && static_cast<unsigned>(*q - '0') <= 9) {
      const int dgt = *q - '0';
      if (n < 9) {
        frac += dgt * scale;
        scale /= 10;
      } else if (n == 9 && dgt >= 5) {
        frac += 1;  // round half away from zero at the ns
      }
      ++n;
      ++q;
    }
    frac_digits = n > 0;
  }
  if (!int_digits && !frac_digits) return false;
  if (q != e) {
    if (*q != 'e' && *q != 'E') return false;
    double x = 0;
    const auto r = std::from_chars(s.data() + (s[0] == '+' ? 1 : 0), e, x);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(x)) return false;
    const double ns = x * 1e9;
    if (!(std::fabs(ns) < 9.2e18)) return false;
    t_ns = std::llround(ns);
    return true;
  }
  const std::int64_t v = secs * kNsPerSecond + frac;
  t_ns = neg ? -v : v;
  return true;
}

bool looks_iso(std::string_view s) {
  return s.size() >= 10 && s[4] == '-' && static_cast<unsigned>(s[0] - '0') <= 9;
}

// Returns true and t_ns, or false with *why explaining (why may be null: then nothing is built).
bool parse_time(std::string_view s, DateCache& cache, std::int64_t& t_ns, std::string* why) {
  if (s.empty()) {
    if (why) *why = "empty time";
    return false;
  }
  if (looks_iso(s)) {
    if (fast_iso(s, cache, t_ns)) return true;
    try {
      t_ns = models::parse_iso8601_utc_ns(s);
      return true;
    } catch (const std::exception& e) {
      if (why) *why = e.what();
      return false;
    }
  }
  if (parse_unix_seconds(s, t_ns)) return true;
  if (why) *why = "neither ISO 8601 UTC nor Unix seconds: " + quoted(s);
  return false;
}

// ---------------------------------------------------------------------------------------------------------
// Numbers

enum class Num { kOk, kNotANumber, kTrailing, kNonFinite };

// Exact fast path for a plain decimal "[-]d+[.d+]" whose digits form an integer w ≤ 2^53 (15–16
// significant digits) with k ≤ 22 fraction digits: w and 10^k are exact doubles, and one IEEE division
// (round to nearest even) gives the correctly rounded value, the one from_chars gives
// (Clinger 1990, "How to read floating point numbers accurately", the fast path). Logger files
// (7–9 decimals) take it; anything else (more digits, exponents, inf/nan, text) returns false and goes
// to from_chars, which then classifies it exactly as before.
inline bool fast_decimal(const char* b, const char* e, double& v) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* p = b;
  const bool neg = p != e && *p == '-';
  if (neg) ++p;
  if (e - p > 16) return false;  // full-precision text (17 significant digits) cannot pass: do not scan it
  std::uint64_t w = 0;
  int digits = 0;  // digits taken into w (leading zeros included: at most 19 keep w below 2^64)
  const char* q = p;
  while (q != e && static_cast<unsigned>(*q - '0') <= 9 && digits < 19) {
    w = w * 10 + static_cast<unsigned>(*q - '0');
    ++digits;
    ++q;
  }
  if (q == p) return false;  // no integer digit (".5", "-", "nan", …): from_chars decides
  int frac = 0;
  if (q != e && *q == '.') {
    ++q;
    const char* f = q;
    while (q != e && static_cast<unsigned>(*q - '0') <= 9 && digits < 19) {
      w = w * 10 + static_cast<unsigned>(*q - '0');
      ++digits;
      ++q;
    }
    frac = static_cast<int>(q - f);
    if (frac == 0) return false;  // "1." : from_chars decides
  }
  if (q != e) return false;  // more digits than 19, an exponent, or text
  if (w > (std::uint64_t{1} << 53) || frac > 22) return false;
  const double x = static_cast<double>(w) / kPow10[frac];  // both exact: one rounding
  v = neg ? -x : x;
  return true;
}

inline Num parse_double(std::string_view s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+' && e - b > 1 && b[1] != '-' && b[1] != '+') ++b;
  if (b == e) return Num::kNotANumber;
  if (fast_decimal(b, e, v)) return Num::kOk;
  const auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc::invalid_argument) return Num::kNotANumber;
  if (r.ec == std::errc::result_out_of_range) return Num::kNonFinite;
  if (r.ptr != e) return Num::kTrailing;
  if (!std::isfinite(v)) return Num::kNonFinite;
  return Num::kOk;
}

inline Num parse_u32(std::string_view s, std::uint32_t& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  if (b == e || static_cast<unsigned>(*b - '0') > 9) return Num::kNotANumber;
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc()) return Num::kNotANumber;  // out of range included
  if (r.ptr != e) return Num::kTrailing;
  return Num::kOk;
}

inline std::string_view trim(const char* b, const char* e) {
  while (b != e && (*b == ' ' || *b == '\t')) ++b;
  while (e != b && (e[-1] == ' ' || e[-1] == '\t')) --e;
  return {b, static_cast<std::size_t>(e - b)};
}

inline bool blank(std::string_view s) {
  for (const char c : s)
    if (c != ' ' && c != '\t') return false;
  return true;
}

// Splits line [p, p + len) at commas into trimmed fields out[0 .. cap); returns the number of fields (which
// may exceed cap: the rest are counted, not stored). p + len + 15 must be readable (LineFile pads its buffer).
inline std::size_t split_fields(const char* p, std::size_t len, std::string_view* out, std::size_t cap) {
  std::size_t n = 0, start = 0;
#if defined(__SSE2__)
  const __m128i comma = _mm_set1_epi8(',');
  for (std::size_t off = 0; off < len; off += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + off));
    unsigned mask = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, comma)));
    if (len - off < 16) mask &= (1u << (len - off)) - 1u;
    while (mask) {
      const std::size_t pos = off + static_cast<unsigned>(__builtin_ctz(mask));
      if (n < cap) out[n] = trim(p + start, p + pos);
      ++n;
      start = pos + 1;
      mask &= mask - 1;
    }
  }
#else
  for (;;) {
    const void* c = std::memchr(p + start, ',', len - start);
    if (!c) break;
    const std::size_t pos = static_cast<std::size_t>(static_cast<const char*>(c) - p);
    if (n < cap) out[n] = trim(p + start, p + pos);
    ++n;
    start = pos + 1;
  }
#endif
  if (n < cap) out[n] = trim(p + start, p + len);
  return n + 1;
}

// ---------------------------------------------------------------------------------------------------------
// LineFile: one open file, lines as string_views into a fixed buffer.

class LineFile {
 public:
  explicit LineFile(const std::string& path) : path_(path), buf_(new char[kBufSize + kPad]()) {
    f_ = std::fopen(path.c_str(), "rb");
    if (!f_) {
      throw std::runtime_error("cannot open '" + path + "' for reading: " +
                               std::generic_category().message(errno));
    }
  }
  ~LineFile() {
    if (f_) std::fclose(f_);
  }
  LineFile(const LineFile&) = delete;
  LineFile& operator=(const LineFile&) = delete;

  /// Next line without its '\n' (and a trailing '\r'). too_long: the line did not fit the buffer and was
  /// skipped (line is then empty). Returns false at the end of the file.
  bool next(std::string_view& line, bool& too_long) {
    too_long = false;
    for (;;) {
      char* const b = buf_.get();
      if (begin_ < end_) {
        const void* nl = std::memchr(b + begin_, '\n', end_ - begin_);
        if (nl) {
          const std::size_t stop = static_cast<std::size_t>(static_cast<const char*>(nl) - b);
          emit(line, stop);
          begin_ = stop + 1;
          return true;
        }
      }
      if (eof_) {
        if (begin_ < end_) {
          emit(line, end_);
          begin_ = end_;
          return true;
        }
        return false;
      }
      if (begin_ == 0 && end_ == kBufSize) {  // a line longer than the buffer: skip to its end
        ++line_no_;
        too_long = true;
        line = {};
        skip_rest_of_line();
        return true;
      }
      if (begin_ > 0) {
        std::memmove(b, b + begin_, end_ - begin_);
        end_ -= begin_;
        begin_ = 0;
      }
      read_more();
    }
  }
  std::uint64_t line_no() const { return line_no_; }
  const std::string& path() const { return path_; }

 private:
  void emit(std::string_view& line, std::size_t stop) {
    const char* b = buf_.get() + begin_;
    std::size_t n = stop - begin_;
    if (n > 0 && b[n - 1] == '\r') --n;
    if (line_no_ == 0 && n >= 3 && std::memcmp(b, "\xEF\xBB\xBF", 3) == 0) {  // UTF-8 BOM
      b += 3;
      n -= 3;
    }
    ++line_no_;
    line = {b, n};
  }
  void read_more() {
    const std::size_t n = std::fread(buf_.get() + end_, 1, kBufSize - end_, f_);
    end_ += n;
    if (n == 0) {
      if (std::ferror(f_)) throw std::runtime_error("read error on '" + path_ + "'");
      eof_ = true;
    }
  }
  void skip_rest_of_line() {
    begin_ = end_ = 0;
    for (;;) {
      const std::size_t n = std::fread(buf_.get(), 1, kBufSize, f_);
      if (n == 0) {
        if (std::ferror(f_)) throw std::runtime_error("read error on '" + path_ + "'");
        eof_ = true;
        return;
      }
      const void* nl = std::memchr(buf_.get(), '\n', n);
      if (nl) {
        begin_ = static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.get()) + 1;
        end_ = n;
        return;
      }
    }
  }

  std::string path_;
  std::FILE* f_ = nullptr;
  std::unique_ptr<char[]> buf_;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
  std::uint64_t line_no_ = 0;
};

// ---------------------------------------------------------------------------------------------------------
// CsvStream: the files of one stream, header mapping, splitting, bad-line accounting, overlap check.

struct ColumnSpec {
  const char* name;
  bool required;
};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += v[i];
  }
  return s;
}

class CsvStream {
 public:
  CsvStream(const char* kind, std::vector<std::string> paths, const std::vector<ColumnSpec>& spec,
            const ColumnMap& map, bool strict, const InputProfile* dialect = nullptr,
            std::vector<std::string> our_names = {})
      : kind_(kind), paths_(std::move(paths)), spec_(spec), strict_(strict), dialect_(dialect),
        our_names_(std::move(our_names)) {
    if (dialect_) {
      for (const char c : dialect_->delimiters) is_delim_[static_cast<unsigned char>(c)] = true;
      if (dialect_->whitespace) is_delim_[static_cast<unsigned char>(' ')] = is_delim_[static_cast<unsigned char>('\t')] = true;
    }
    if (paths_.empty()) throw std::invalid_argument(std::string(kind_) + " input: no files given");
    // The map's keys must be ours; two of ours may not read the same file column.
    for (const auto& entry : map) {
      const std::string& ours = entry.first;  // (a named reference: C++17 lambdas cannot capture bindings)
      const std::string& theirs = entry.second;
      const auto it = std::find_if(spec_.begin(), spec_.end(), [&](const ColumnSpec& c) { return ours == c.name; });
      if (it == spec_.end()) {
        std::vector<std::string> known;
        for (const auto& c : spec_) known.emplace_back(c.name);
        throw std::invalid_argument(std::string(kind_) + " column map: unknown column '" + ours +
                                    "' (known: " + join(known) + ")");
      }
      if (theirs.empty()) {
        throw std::invalid_argument(std::string(kind_) + " column map: empty file column name for '" + ours + "'");
      }
    }
    for (const auto& c : spec_) {
      const auto it = map.find(c.name);
      file_names_.push_back(it == map.end() ? std::string(c.name) : it->second);
    }
    for (std::size_t i = 0; i < file_names_.size(); ++i) {
      for (std::size_t j = i + 1; j < file_names_.size(); ++j) {
        if (file_names_[i] == file_names_[j]) {
          throw std::invalid_argument(std::string(kind_) + " column map: '" + spec_[i].name + "' and '" +
                                      spec_[j].name + "' both read file column '" + file_names_[i] + "'");
        }
      }
    }
    // Check every file now, before any sample is read: a missing column found after hours of processing
    // would waste them.
    for (const auto& p : paths_) layouts_.push_back(read_layout(p));
  }

  /// Advances to the next data line with the right number of fields. false at the end of all files.
  bool next_line() {
    for (;;) {
      if (!file_ && !open_next()) return false;
      std::string_view line;
      bool too_long = false;
      if (!file_->next(line, too_long)) {
        finish_file();
        continue;
      }
      if (too_long) {
        ++stats_.lines_read;
        bad(BadLine::kLineTooLong, "line longer than 1 MiB skipped");
        continue;
      }
      if (blank(line)) continue;
      // An input profile's lines (input_profile.hpp): comments and other sentences are not data; the
      // checksum is checked and removed. The native formats pass one untaken branch here.
      int pre = 1;
      if (__builtin_expect(dialect_ != nullptr, 0) && (pre = dialect_line(line)) == 0) continue;
      ++stats_.lines_read;
      if (pre < 0) continue;  // a bad checksum, counted
      if (!windows_.empty() && skip_by_time(line)) continue;
      const Layout& lay = layouts_[file_index_];
      const std::size_t n = __builtin_expect(dialect_ != nullptr, 0) ? split_dialect(line, fields_.data(), fields_.size())
                                     : split_fields(line.data(), line.size(), fields_.data(), fields_.size());
      if (n != lay.n_fields) {
        if (wants_message()) {
          bad(BadLine::kFieldCount, std::to_string(n) + " fields, the header has " + std::to_string(lay.n_fields));
        } else {
          bad(BadLine::kFieldCount, {});
        }
        continue;
      }
      return true;
    }
  }

  bool has(std::size_t col) const { return index_[col] >= 0; }
  std::string_view field(std::size_t col) const { return fields_[static_cast<std::size_t>(index_[col])]; }

  bool number(std::size_t col, double& v) {
    const Num r = parse_double(field(col), v);
    if (r == Num::kOk) return true;
    switch (r) {
      case Num::kNotANumber: bad_field(BadLine::kNotANumber, col, "not a number"); break;
      case Num::kTrailing: bad_field(BadLine::kTrailingText, col, "text after the number (units belong in the header)"); break;
      default: bad_field(BadLine::kNonFinite, col, "non-finite or out of double range"); break;
    }
    return false;
  }
  /// v (already read from col) within [lo, hi]; else the line is bad (kOutOfRange; strict: throws).
  bool in_range(std::size_t col, double v, double lo, double hi, const char* unit) {
    if (v >= lo && v <= hi) return true;
    if (wants_message()) {
      char range[96];
      std::snprintf(range, sizeof range, " (allowed [%g, %g] %s)", lo, hi, unit);
      bad(BadLine::kOutOfRange, "out of range in column " + column_label(col) + ": " + quoted(field(col)) + range);
    } else {
      bad(BadLine::kOutOfRange, {});
    }
    return false;
  }
  /// Strict streams: throws "file:line: detail".
  [[noreturn]] void refuse(const std::string& detail) { throw std::runtime_error(where() + ": " + detail); }
  std::uint64_t line_no() const { return file_ ? file_->line_no() : 0; }
  bool u32(std::size_t col, std::uint32_t& v) {
    const Num r = parse_u32(field(col), v);
    if (r == Num::kOk) return true;
    if (r == Num::kTrailing) {
      bad_field(BadLine::kTrailingText, col, "text after the integer");
    } else {
      bad_field(BadLine::kNotANumber, col, "not a non-negative 32-bit integer");
    }
    return false;
  }
  bool time(std::size_t col, std::int64_t& t_ns) {
    const std::string_view s = field(col);
    if (parse_time(s, cache_, t_ns, nullptr)) return true;
    std::string why;
    if (wants_message()) parse_time(s, cache_, t_ns, &why);
    bad(BadLine::kBadTime, wants_message() ? "bad time in column " + column_label(col) + ": " + why : std::string());
    return false;
  }

  /// Light read: lines whose time lies outside these windows are passed over (sorted, merged here).
  void set_windows(TimeWindows w) {
    std::sort(w.begin(), w.end());
    windows_.clear();
    for (const auto& x : w) {
      if (x.second < x.first) continue;
      if (!windows_.empty() && x.first <= windows_.back().second) {
        windows_.back().second = std::max(windows_.back().second, x.second);
      } else {
        windows_.push_back(x);
      }
    }
    window_cursor_ = 0;
  }

  /// A sample with time t_ns is about to be returned: check it does not start before the previous file ended.
  void accept(std::int64_t t_ns) {
    note_time(t_ns);
    ++stats_.samples;
  }

  const ReaderStats& stats() const { return stats_; }

 private:
  // The overlap check and the file's last time, for returned and light-skipped lines alike.
  void note_time(std::int64_t t_ns) {
    if (first_in_file_) {
      first_in_file_ = false;
      detail::check_file_order(kind_, have_prev_, prev_last_t_, prev_path_, t_ns, file_->path(),
                               "line " + std::to_string(file_->line_no()));
    }
    last_t_ = t_ns;
    ++samples_in_file_;
  }

  // Light read: parses the time field only (as time() does, same cache); true when it parses and lies
  // outside every window: the line is then counted as skipped. A time that does not parse is left to
  // the full path, which reports it as usual.
  bool skip_by_time(std::string_view line) {
    const char* p = line.data();
    const char* const e = p + line.size();
    for (int k = index_[0]; k > 0; --k) {
      const void* c = std::memchr(p, ',', static_cast<std::size_t>(e - p));
      if (!c) return false;  // too few fields: the full path counts it
      p = static_cast<const char*>(c) + 1;
    }
    const char* c = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(e - p)));
    std::int64_t t_ns = 0;
    if (!parse_time(trim(p, c ? c : e), cache_, t_ns, nullptr)) return false;
    if (in_windows(t_ns)) return false;
    ++stats_.skipped;
    note_time(t_ns);
    return true;
  }

  // As the pipeline's light pass: the cursor follows the stream, and steps back for a time going back.
  bool in_windows(std::int64_t t) {
    if (window_cursor_ == windows_.size()) {
      if (t > windows_.back().second) return false;
      window_cursor_ = windows_.size() - 1;
    }
    while (window_cursor_ > 0 && t < windows_[window_cursor_].first) --window_cursor_;
    while (window_cursor_ < windows_.size() && t > windows_[window_cursor_].second) ++window_cursor_;
    return window_cursor_ < windows_.size() && t >= windows_[window_cursor_].first;
  }

  struct Layout {
    std::vector<int> index;  // our column → field index in this file, -1 = absent (optional)
    std::size_t n_fields = 0;
    bool empty = false;  // no header line at all
  };

  Layout read_layout(const std::string& path) {
    LineFile f(path);
    std::string_view line;
    bool too_long = false;
    Layout lay;
    std::vector<std::string> header;
    if (dialect_ && !dialect_->names.empty()) {
      header = dialect_->names;  // a file without a header line: the profile names its fields
    } else {
      if (dialect_) skip_preamble(f);
      for (;;) {
        if (!f.next(line, too_long)) {
          lay.empty = true;
          return lay;
        }
        if (too_long) throw std::runtime_error("'" + path + "': header line longer than 1 MiB");
        if (!blank(line) && !(dialect_ && is_comment(line))) break;
      }
      if (dialect_) {
        std::vector<std::string_view> v(4096);
        const std::size_t n = split_dialect(line, v.data(), v.size());
        for (std::size_t i = 0; i < std::min(n, v.size()); ++i) header.emplace_back(v[i]);
      } else {
        const char* p = line.data();
        const char* const e = p + line.size();
        for (;;) {
          const char* c = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(e - p)));
          header.emplace_back(trim(p, c ? c : e));
          if (!c) break;
          p = c + 1;
        }
      }
    }
    lay.n_fields = header.size();
    lay.index.assign(spec_.size(), -1);
    for (std::size_t i = 0; i < spec_.size(); ++i) {
      const std::string& want = file_names_[i];
      int found = -1;
      for (std::size_t k = 0; k < header.size(); ++k) {
        if (header[k] != want) continue;
        if (found >= 0) {
          throw std::runtime_error("'" + path + "' line " + std::to_string(f.line_no()) + ": column '" + want +
                                   "' appears twice in the header (" + join(header) + ")");
        }
        found = static_cast<int>(k);
      }
      if (found < 0 && spec_[i].required) {
        const std::string ours = i < our_names_.size() ? our_names_[i] : std::string(spec_[i].name);
        const std::string label = want == ours ? "'" + want + "'" : "'" + want + "' (mapped from " + ours + ")";
        throw std::runtime_error("'" + path + "': missing " + std::string(kind_) + " column " + label +
                                 "; header found (line " + std::to_string(f.line_no()) + "): " + join(header));
      }
      lay.index[i] = found;
    }
    fields_.resize(std::max(fields_.size(), lay.n_fields));
    return lay;
  }

  bool open_next() {
    const std::size_t next = started_ ? file_index_ + 1 : 0;
    if (next >= paths_.size()) return false;
    started_ = true;
    file_index_ = next;
    file_ = std::make_unique<LineFile>(paths_[file_index_]);
    index_ = layouts_[file_index_].index.data();
    ++stats_.files_opened;
    first_in_file_ = true;
    samples_in_file_ = 0;
    if (dialect_) {
      skip_preamble(*file_);
      if (!dialect_->names.empty()) return true;  // no header line
    }
    if (!layouts_[file_index_].empty) {  // skip blank lines and the header
      std::string_view line;
      bool too_long = false;
      while (file_->next(line, too_long) && (blank(line) || (dialect_ && is_comment(line)))) {
      }
    }
    return true;
  }

  void finish_file() {
    if (samples_in_file_ > 0) {
      have_prev_ = true;
      prev_last_t_ = last_t_;
      prev_path_ = file_->path();
    }
    file_.reset();
  }

  bool wants_message() const { return strict_ || stats_.messages.size() < ReaderStats::kMaxMessages; }

  std::string where() const { return file_->path() + ":" + std::to_string(file_->line_no()); }

  [[gnu::noinline, gnu::cold]] std::string column_label(std::size_t col) const {  // (error path: kept out of u32/number)
    const std::string& theirs = file_names_[col];
    if (col < our_names_.size() && our_names_[col] != theirs) return "'" + theirs + "' (" + our_names_[col] + ")";
    return theirs == spec_[col].name ? "'" + theirs + "'" : "'" + theirs + "' (" + spec_[col].name + ")";
  }

  void bad(BadLine r, const std::string& detail) {
    if (strict_) throw std::runtime_error(where() + ": " + detail);
    if (stats_.messages.size() < ReaderStats::kMaxMessages) {
      stats_.add_bad(r, where(), detail);
    } else {
      ++stats_.bad[static_cast<std::size_t>(r)];
    }
  }

  void bad_field(BadLine r, std::size_t col, const char* what) {
    if (wants_message()) {
      bad(r, std::string(what) + " in column " + column_label(col) + ": " + quoted(field(col)));
    } else {
      bad(r, {});
    }
  }

  const char* kind_;
  std::vector<std::string> paths_;
  std::vector<ColumnSpec> spec_;
  std::vector<std::string> file_names_;  // our column → the file's column name
  std::vector<Layout> layouts_;
  bool strict_;
  std::vector<std::string_view> fields_;
  const int* index_ = nullptr;  // layouts_[file_index_].index
  std::unique_ptr<LineFile> file_;
  std::size_t file_index_ = 0;
  bool started_ = false;
  bool first_in_file_ = true;
  std::uint64_t samples_in_file_ = 0;
  std::int64_t last_t_ = 0;
  bool have_prev_ = false;
  std::int64_t prev_last_t_ = 0;
  std::string prev_path_;
  DateCache cache_;
  ReaderStats stats_;
  TimeWindows windows_;  // light read; empty: read every line in full
  std::size_t window_cursor_ = 0;
  const InputProfile* dialect_;  // null: the native formats
  bool is_delim_[256] = {};
  std::vector<std::string> our_names_;

  // --- input profiles (input_profile.hpp) ---
 public:
  /// A bad time found by the caller (profile time formats): counted as kBadTime with the column named.
  bool bad_time(std::size_t col, const std::string& why) {
    bad(BadLine::kBadTime, wants_message() ? "bad time in column " + column_label(col) + ": " + why : std::string());
    return false;
  }
  bool wants_detail() const { return wants_message(); }

 private:
  bool is_comment(std::string_view line) const {
    if (dialect_->comment.empty()) return false;
    const std::string_view t = trim(line.data(), line.data() + line.size());
    return t.substr(0, dialect_->comment.size()) == dialect_->comment;
  }
  void skip_preamble(LineFile& f) {
    std::string_view line;
    bool too_long = false;
    for (std::uint32_t i = 0; i < dialect_->skip_lines; ++i)
      if (!f.next(line, too_long)) return;
  }
  // Hex digits → value. Not std::from_chars<unsigned>(…, 16): that instantiation is shared with parse_u32,
  // and using it here took it out of line from TriaxReader::next (+19 M instructions on 432 k lines, callgrind).
  static bool hex_digits(std::string_view s, std::uint32_t& v) {
    v = 0;
    for (const char c : s) {
      const unsigned d = c >= '0' && c <= '9' ? static_cast<unsigned>(c - '0')
                         : c >= 'a' && c <= 'f' ? static_cast<unsigned>(c - 'a' + 10)
                         : c >= 'A' && c <= 'F' ? static_cast<unsigned>(c - 'A' + 10) : 16u;
      if (d > 15) return false;
      v = v * 16 + d;
    }
    return !s.empty();
  }
  // 0: not data (comment, another sentence); 1: data (checksum removed); -1: bad checksum (counted).
  // (Out of line and cold, like split_dialect: the native formats' next_line keeps its shape.)
  [[gnu::noinline, gnu::cold]] int dialect_line(std::string_view& line) {
    if (is_comment(line)) return 0;
    const InputProfile& d = *dialect_;
    if (!d.sentence.empty()) {
      const std::string_view t = trim(line.data(), line.data() + line.size());
      if (t.size() <= d.sentence.size() || t.substr(0, d.sentence.size()) != d.sentence ||
          !is_delim_[static_cast<unsigned char>(t[d.sentence.size()])])
        return 0;
      line = t;
    }
    if (d.checksum == InputProfile::Checksum::kNone) return 1;
    const std::size_t star = line.rfind('*');
    if (d.checksum == InputProfile::Checksum::kStrip) {
      if (star != std::string_view::npos) line = line.substr(0, star);
      return 1;
    }
    if (d.checksum == InputProfile::Checksum::kNovatelCrc32) {
      // NovAtel ASCII: "#...*xxxxxxxx", the CRC-32 (reflected polynomial 0xEDB88320, initial 0, no final
      // XOR) of the bytes between '#' and '*', eight hex digits.
      const std::string_view tl =
          star == std::string_view::npos ? std::string_view() : trim(line.data() + star + 1, line.data() + line.size());
      std::uint32_t want32 = 0;
      if (star == std::string_view::npos || tl.size() != 8 || !hex_digits(tl, want32) || line.empty() || line[0] != '#') {
        bad(BadLine::kNotANumber, wants_message() ? "checksum: no NovAtel '*xxxxxxxx' CRC at the end of the line" : std::string());
        return -1;
      }
      std::uint32_t c = 0;
      for (std::size_t i = 1; i < star; ++i) {
        c ^= static_cast<unsigned char>(line[i]);
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
      }
      if (c != want32) {
        if (wants_message()) {
          char m[96];
          std::snprintf(m, sizeof m, "checksum: the line's CRC-32 is %08x, its '*' field says %08x", c, want32);
          bad(BadLine::kNotANumber, m);
        } else {
          bad(BadLine::kNotANumber, {});
        }
        return -1;
      }
      line = line.substr(0, star);
      return 1;
    }
    // NMEA: "$...*hh", hh = XOR of the bytes between '$' and '*', two hex digits.
    const std::string_view tail = star == std::string_view::npos ? std::string_view() : trim(line.data() + star + 1, line.data() + line.size());
    std::uint32_t want = 0;
    if (star == std::string_view::npos || tail.size() != 2 || !hex_digits(tail, want) || line.empty() || line[0] != '$') {
      bad(BadLine::kNotANumber, wants_message() ? "checksum: no NMEA '*hh' at the end of the line" : std::string());
      return -1;
    }
    unsigned x = 0;
    for (std::size_t i = 1; i < star; ++i) x ^= static_cast<unsigned char>(line[i]);
    if (x != want) {
      if (wants_message()) {
        char m[96];
        std::snprintf(m, sizeof m, "checksum: the line's XOR is %02X, its '*hh' says %02X", x, want);
        bad(BadLine::kNotANumber, m);
      } else {
        bad(BadLine::kNotANumber, {});
      }
      return -1;
    }
    line = line.substr(0, star);
    return 1;
  }
  // Splits at any delimiter character (whitespace: runs of spaces/tabs, no leading empty field).
  [[gnu::noinline, gnu::cold]] std::size_t split_dialect(std::string_view line, std::string_view* out,
                                                          std::size_t cap) const {
    const char* p = line.data();
    const char* const e = p + line.size();
    std::size_t n = 0;
    if (dialect_->whitespace) {
      for (;;) {
        while (p != e && is_delim_[static_cast<unsigned char>(*p)]) ++p;
        if (p == e) return n;
        const char* b = p;
        while (p != e && !is_delim_[static_cast<unsigned char>(*p)]) ++p;
        if (n < cap) out[n] = {b, static_cast<std::size_t>(p - b)};
        ++n;
      }
    }
    const char* b = p;
    for (; p != e; ++p) {
      if (!is_delim_[static_cast<unsigned char>(*p)]) continue;
      if (n < cap) out[n] = trim(b, p);
      ++n;
      b = p + 1;
    }
    if (n < cap) out[n] = trim(b, e);
    return n + 1;
  }
};

const std::vector<ColumnSpec>& triax_spec() {
  static const std::vector<ColumnSpec> s = {{"time", true},    {"ax_mps2", true},   {"ay_mps2", true},
                                            {"az_mps2", true}, {"v_mps2", true},    {"temp_degC", true},
                                            {"seq", false},    {"status", false}};
  return s;
}
const std::vector<ColumnSpec>& nav_spec() {
  static const std::vector<ColumnSpec> s = {
      {"time", true},        {"lat_deg", true},     {"lon_deg", true},  {"depth_m", true},
      {"v_east_mps", true},  {"v_north_mps", true}, {"v_up_mps", false}, {"heading_deg", true},
      {"pitch_deg", true},   {"roll_deg", true},    {"quality", false}};
  return s;
}
const std::vector<ColumnSpec>& ties_spec() {
  static const std::vector<ColumnSpec> s = {{"t_start", true}, {"t_end", true},  {"lat_deg", true},
                                            {"lon_deg", true}, {"depth_m", true}, {"g_mgal", true},
                                            {"sigma_mgal", true}};
  return s;
}
std::vector<std::string> names(const std::vector<ColumnSpec>& spec) {
  std::vector<std::string> v;
  for (const auto& c : spec) v.emplace_back(c.name);
  return v;
}

}  // namespace

#ifndef AUVGRAV_CSV_STREAM_ONLY  // (input_profile_readers.cpp includes this file for CsvStream alone)
namespace detail {
bool fast_iso_time(std::string_view s, DateCache& cache, std::int64_t& t_ns) { return fast_iso(s, cache, t_ns); }
bool unix_seconds_time(std::string_view s, std::int64_t& t_ns) { return parse_unix_seconds(s, t_ns); }
bool fast_decimal_number(std::string_view s, double& v) { return fast_decimal(s.data(), s.data() + s.size(), v); }
}  // namespace detail

std::int64_t parse_time_field(std::string_view text) {
  DateCache cache;
  std::int64_t t = 0;
  std::string why;
  if (!parse_time(trim(text.data(), text.data() + text.size()), cache, t, &why)) throw std::invalid_argument(why);
  return t;
}

// ---------------------------------------------------------------------------------------------------------
// TriaxReader

struct TriaxReader::Impl {
  Impl(std::vector<std::string> paths, const ColumnMap& map)
      : s("triax", std::move(paths), triax_spec(), map, false) {}
  CsvStream s;
  std::uint32_t counter = 0;
};

TriaxReader::TriaxReader(std::vector<std::string> paths, const ColumnMap& map)
    : impl_(std::make_unique<Impl>(std::move(paths), map)) {}
TriaxReader::~TriaxReader() = default;

bool TriaxReader::next(TriaxSample& out) {
  CsvStream& s = impl_->s;
  while (s.next_line()) {
    TriaxSample x;
    if (!s.time(0, x.t_ns) || !s.number(1, x.ax_mps2) || !s.number(2, x.ay_mps2) || !s.number(3, x.az_mps2) ||
        !s.number(4, x.v_mps2) || !s.number(5, x.temp_degC)) {
      continue;
    }
    const bool has_seq = s.has(6);
    if (has_seq && !s.u32(6, x.seq)) continue;
    if (s.has(7) && !s.u32(7, x.status)) continue;
    s.accept(x.t_ns);
    // (A light read numbers the lines it passed over too, so the numbers are those of a full read
    // unless a passed-over line would have been a bad one.)
    if (!has_seq) x.seq = impl_->counter++ + static_cast<std::uint32_t>(s.stats().skipped);
    out = x;
    return true;
  }
  return false;
}

const ReaderStats& TriaxReader::stats() const { return impl_->s.stats(); }

bool TriaxReader::restrict_to_windows(TimeWindows windows) {
  impl_->s.set_windows(std::move(windows));
  return true;
}

const std::vector<std::string>& TriaxReader::columns() {
  static const std::vector<std::string> v = names(triax_spec());
  return v;
}

// ---------------------------------------------------------------------------------------------------------
// NavReader

struct NavReader::Impl {
  Impl(std::vector<std::string> paths, const ColumnMap& map) : s("nav", std::move(paths), nav_spec(), map, false) {}
  CsvStream s;
};

NavReader::NavReader(std::vector<std::string> paths, const ColumnMap& map)
    : impl_(std::make_unique<Impl>(std::move(paths), map)) {}
NavReader::~NavReader() = default;

bool NavReader::next(NavSample& out) {
  CsvStream& s = impl_->s;
  while (s.next_line()) {
    NavSample x;
    if (!s.time(0, x.t_ns) || !s.number(1, x.lat_deg) || !s.number(2, x.lon_deg) || !s.number(3, x.depth_m) ||
        !s.number(4, x.v_east_mps) || !s.number(5, x.v_north_mps)) {
      continue;
    }
    if (s.has(6) && !s.number(6, x.v_up_mps)) continue;
    if (!s.number(7, x.heading_deg) || !s.number(8, x.pitch_deg) || !s.number(9, x.roll_deg)) continue;
    if (s.has(10) && !s.u32(10, x.quality)) continue;
    // Geographic domain (csv_reader.hpp, BadLine::kOutOfRange); depth, speed, pitch and roll ranges are the
    // engine's (engine::Reject::kNavOutOfRange).
    if (!s.in_range(1, x.lat_deg, -90, 90, "deg") || !s.in_range(2, x.lon_deg, -360, 360, "deg") ||
        !s.in_range(7, x.heading_deg, -360, 360, "deg"))
      continue;
    s.accept(x.t_ns);
    out = x;
    return true;
  }
  return false;
}

const ReaderStats& NavReader::stats() const { return impl_->s.stats(); }

const std::vector<std::string>& NavReader::columns() {
  static const std::vector<std::string> v = names(nav_spec());
  return v;
}

// ---------------------------------------------------------------------------------------------------------
// Ties

std::vector<GravityTie> read_ties(const std::string& path, const ColumnMap& map) {
  CsvStream s("ties", {path}, ties_spec(), map, true);
  std::vector<GravityTie> ties;
  std::vector<std::uint64_t> lines;  // of each tie, for the overlap message
  while (s.next_line()) {
    GravityTie t;
    double g_mgal = 0, sigma_mgal = 0;
    // strict stream: any failure below throws "file:line: reason"
    s.time(0, t.t_start_ns);
    s.time(1, t.t_end_ns);
    s.number(2, t.lat_deg);
    s.number(3, t.lon_deg);
    s.number(4, t.depth_m);
    s.number(5, g_mgal);
    s.number(6, sigma_mgal);
    // Domain (csv_reader.hpp): a strict stream throws "file:line: out of range in column …".
    if (t.t_end_ns <= t.t_start_ns) s.refuse("t_end must be after t_start");
    s.in_range(2, t.lat_deg, -90, 90, "deg");
    s.in_range(3, t.lon_deg, -360, 360, "deg");
    s.in_range(4, t.depth_m, -50, 12000, "m");
    s.in_range(5, g_mgal, 970000, 990000, "mGal (absolute gravity at the sensor)");
    if (!(sigma_mgal > 0))
      s.refuse("sigma_mgal must be > 0 (every tie has an uncertainty), got '" + std::string(s.field(6)) + "'");
    s.in_range(6, sigma_mgal, 0, 1000, "mGal");
    for (std::size_t i = 0; i < ties.size(); ++i) {
      if (t.t_start_ns < ties[i].t_end_ns && ties[i].t_start_ns < t.t_end_ns)
        s.refuse(std::string(t.t_start_ns == ties[i].t_start_ns && t.t_end_ns == ties[i].t_end_ns
                                 ? "the same tie window as line "
                                 : "the tie window overlaps that of line ") +
                 std::to_string(lines[i]) + " ([" + models::format_iso8601_utc_ns(ties[i].t_start_ns) + ", " +
                 models::format_iso8601_utc_ns(ties[i].t_end_ns) + "])");
    }
    t.g_mps2 = mps2_from_mgal(g_mgal);
    t.sigma_mps2 = mps2_from_mgal(sigma_mgal);
    s.accept(t.t_start_ns);
    ties.push_back(t);
    lines.push_back(s.line_no());
  }
  return ties;
}

#endif  // AUVGRAV_CSV_STREAM_ONLY
}  // namespace auvgrav::io

#include "auvgrav/io/formats/csv.hpp"

#include "auvgrav/models/time.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

// Header-only: dragonbox inlined here instead of a call into libfmt.so for every number.
#define FMT_HEADER_ONLY
#include <fmt/format.h>  // fmt::detail::dragonbox::to_decimal

namespace auvgrav::io {
namespace {
constexpr std::size_t kBufSize = 1 << 20;
constexpr std::int64_t kNsPerDay = 86400LL * 1'000'000'000LL;

void two(char* p, std::int64_t v) {
  p[0] = static_cast<char>('0' + v / 10);
  p[1] = static_cast<char>('0' + v % 10);
}
}  // namespace

namespace {
constexpr char kDigits2[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";
constexpr std::uint64_t kPow10[20] = {1ULL,
                                      10ULL,
                                      100ULL,
                                      1000ULL,
                                      10000ULL,
                                      100000ULL,
                                      1000000ULL,
                                      10000000ULL,
                                      100000000ULL,
                                      1000000000ULL,
                                      10000000000ULL,
                                      100000000000ULL,
                                      1000000000000ULL,
                                      10000000000000ULL,
                                      100000000000000ULL,
                                      1000000000000000ULL,
                                      10000000000000000ULL,
                                      100000000000000000ULL,
                                      1000000000000000000ULL,
                                      10000000000000000000ULL};
// Number of decimal digits of d ≥ 1.
int count_digits(std::uint64_t d) {
  const int bits = 64 - __builtin_clzll(d);
  const int t = (bits * 1233) >> 12;  // ≈ bits·log10(2)
  return t + (d >= kPow10[t] ? 1 : 0);
}
// Two digits of r < 100 at p.
inline void two_digits(std::uint32_t r, char* p) { std::memcpy(p, kDigits2 + 2 * r, 2); }
// Exactly 8 decimal digits of v < 10^8 at p (x/100 for x < 10^4 as (x·5243) >> 19, exact there).
inline void write8(std::uint32_t v, char* p) {
  const std::uint32_t hi = v / 10000, lo = v % 10000;
  const std::uint32_t a = (hi * 5243) >> 19, c = (lo * 5243) >> 19;
  two_digits(a, p);
  two_digits(hi - 100 * a, p + 2);
  two_digits(c, p + 4);
  two_digits(lo - 100 * c, p + 6);
}
// Exactly `width` ≤ 8 decimal digits of v < 10^width at p … p + width − 1.
void write_width32(std::uint32_t v, int width, char* p) {
  if (width == 8) {
    write8(v, p);
    return;
  }
  char* q = p + width;
  while (width >= 2) {
    q -= 2;
    two_digits(v % 100, q);
    v /= 100;
    width -= 2;
  }
  if (width == 1) *--q = static_cast<char>('0' + v);
}
// Exactly `width` decimal digits of v (zero-padded; v < 10^width) at p … p + width − 1.
void write_width(std::uint64_t v, int width, char* p) {
  while (width > 8) {  // the low 8 digits, then the rest
    write8(static_cast<std::uint32_t>(v % 100000000), p + width - 8);
    v /= 100000000;
    width -= 8;
  }
  write_width32(static_cast<std::uint32_t>(v), width, p);
}
}  // namespace

char* format_fixed(double v, int decimals, char* out) {
  static constexpr double kScale[10] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};  // exact doubles
  if (decimals >= 0 && decimals <= 9 && std::isfinite(v)) {
    const double P = kScale[decimals];
    const double p = v * P;
    if (std::abs(p) < 0x1p52) {
      // p = v·P rounded; below 2⁵² its ulp u ≤ 1/2 divides both p and the integer r nearest to it, so
      // p − r is exact and, unless it is ±1/2, at most 1/2 − u from r, while the exact v·P is within u/2
      // of p: v·P rounds to r too. At ±1/2 (a tie in p, whatever the exact product) std::to_chars decides.
      const double r = std::nearbyint(p);
      if (std::abs(p - r) < 0.5) {
        char* q = out;
        if (std::signbit(v)) *q++ = '-';
        const auto n = static_cast<std::uint64_t>(std::abs(r));
        const std::uint64_t whole = n / kPow10[decimals], frac = n % kPow10[decimals];
        const int w = whole == 0 ? 1 : count_digits(whole);
        write_width(whole, w, q);
        q += w;
        if (decimals > 0) {
          *q++ = '.';
          write_width(frac, decimals, q);
          q += decimals;
        }
        return q;
      }
    }
  }
  return std::to_chars(out, out + 311 + std::max(decimals, 0), v, std::chars_format::fixed, decimals).ptr;
}

char* format_shortest(double v, char* out) {
  if (!std::isfinite(v) || v == 0.0) return std::to_chars(out, out + 32, v).ptr;  // nan, inf, ±0
  const auto dec = fmt::detail::dragonbox::to_decimal(v);  // v = significand · 10^exponent, shortest
  char* const start = out;
  if (std::signbit(v)) *out++ = '-';
  const std::uint64_t d = dec.significand;
  const int n = count_digits(d);
  const int e = dec.exponent;
  const int x = n - 1 + e;  // scientific exponent
  const int ax = x < 0 ? -x : x;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (ax >= 100 ? 3 : 2);
  const int fix_len = e >= 0 ? n + e : (n + e > 0 ? n + 1 : 2 - e);
  if (fix_len <= sci_len) {
    if (e >= 0) {
      // to_chars writes an integer's exact digits in fixed form; below 2^53 they are the shortest ones.
      if (std::fabs(v) >= 9007199254740992.0) return std::to_chars(start, start + 32, v).ptr;
      write_width(d, n, out);
      for (int i = 0; i < e; ++i) out[n + i] = '0';
      return out + n + e;
    }
    if (n + e > 0) {  // ddd.ddd: all n digits one place right, then the integer part back over the gap
      // (a division by the run-time 10^fd costs a 64-bit divide, ~40 cycles: a third of a number's cost)
      const int ip = n + e;
      write_width(d, n, out + 1);
      std::memmove(out, out + 1, static_cast<std::size_t>(ip));
      out[ip] = '.';
      return out + n + 1;
    }
    const int zeros = -(n + e);  // 0.000ddd
    out[0] = '0';
    out[1] = '.';
    for (int i = 0; i < zeros; ++i) out[2 + i] = '0';
    write_width(d, n, out + 2 + zeros);
    return out + 2 + zeros + n;
  }
  if (n > 1) {  // d.ddde±xx
    write_width(d, n, out + 1);
    out[0] = out[1];
    out[1] = '.';
    out += n + 1;
  } else {
    *out++ = static_cast<char>('0' + d);
  }
  *out++ = 'e';
  *out++ = x < 0 ? '-' : '+';
  if (ax >= 100) {
    write_width(static_cast<std::uint64_t>(ax), 3, out);
    return out + 3;
  }
  write_width(static_cast<std::uint64_t>(ax), 2, out);
  return out + 2;
}

std::size_t format_time(std::int64_t t_ns, char* out, std::int64_t& cached_day, char* cached_date) {
  std::int64_t day = t_ns / kNsPerDay;
  std::int64_t rem = t_ns % kNsPerDay;
  if (rem < 0) {
    rem += kNsPerDay;
    --day;
  }
  if (day != cached_day) {
    // The date of t_ns itself (day * kNsPerDay overflows on the earliest day of the int64 range).
    const std::string s = models::format_iso8601_utc_ns(t_ns);  // YYYY-MM-DDT...
    std::memcpy(cached_date, s.data(), 10);
    cached_day = day;
  }
  std::memcpy(out, cached_date, 10);
  out[10] = 'T';
  const std::int64_t secs = rem / 1'000'000'000LL;
  std::int64_t ns = rem % 1'000'000'000LL;
  two(out + 11, secs / 3600);
  out[13] = ':';
  two(out + 14, (secs / 60) % 60);
  out[16] = ':';
  two(out + 17, secs % 60);
  out[19] = '.';
  for (int i = 28; i >= 20; --i) {
    out[i] = static_cast<char>('0' + ns % 10);
    ns /= 10;
  }
  out[29] = 'Z';
  return 30;
}

CsvWriter::CsvWriter(const std::string& path, std::string_view header) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot open '" + path + "' for writing");
  buf_ = static_cast<char*>(std::malloc(kBufSize));
  if (!buf_) throw std::bad_alloc();
  std::memcpy(buf_, header.data(), header.size());
  len_ = header.size();
  buf_[len_++] = '\n';
}

CsvWriter::~CsvWriter() {
  try {
    close();
  } catch (...) {
  }
  std::free(buf_);
}

void CsvWriter::reserve(std::size_t n) {
  if (len_ + n > kBufSize) {
    if (std::fwrite(buf_, 1, len_, file_) != len_) throw std::runtime_error("write error on '" + path_ + "'");
    len_ = 0;
  }
}

void CsvWriter::sep() {
  if (!first_) buf_[len_++] = ',';
  first_ = false;
}

CsvWriter& CsvWriter::time(std::int64_t t_ns) {
  reserve(40);
  sep();
  len_ += format_time(t_ns, buf_ + len_, cached_day_, date_);
  return *this;
}

CsvWriter& CsvWriter::num(double v) {
  reserve(40);
  sep();
  len_ = static_cast<std::size_t>(format_shortest(v, buf_ + len_) - buf_);
  return *this;
}

CsvWriter& CsvWriter::nums(std::initializer_list<double> v) {
  reserve(40 * v.size());
  char* p = buf_ + len_;
  for (const double x : v) {
    if (!first_) *p++ = ',';
    first_ = false;
    p = format_shortest(x, p);
  }
  len_ = static_cast<std::size_t>(p - buf_);
  return *this;
}

CsvWriter& CsvWriter::integer(std::int64_t v) {
  reserve(40);
  sep();
  const auto r = std::to_chars(buf_ + len_, buf_ + len_ + 24, v);
  len_ = static_cast<std::size_t>(r.ptr - buf_);
  return *this;
}

void CsvWriter::end_row() {
  reserve(2);
  buf_[len_++] = '\n';
  first_ = true;
}

void CsvWriter::close() {
  if (!file_) return;
  const bool ok = std::fwrite(buf_, 1, len_, file_) == len_;
  len_ = 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw std::runtime_error("write error on '" + path_ + "'");
}

}  // namespace auvgrav::io

// Differential: the CSV readers' time fast paths against their slow paths.
//   - ISO 8601: io::detail::fast_iso_time (with its date cache, over the input's lines in order, and with a
//     fresh cache) must accept only what models::parse_iso8601_utc_ns accepts, with the same value;
//     io::parse_time_field (the readers' full path) must agree with both and throw only std::invalid_argument.
//   - Unix seconds: io::detail::unix_seconds_time against an exact reference written here (128-bit
//     integers: all digits to 10 decimals, then round half away from zero at the ns), for "[+|-]d*[.d*]".
//   - Formatting: the first 8 bytes as an int64 time; io::format_time (CsvWriter) must print what
//     models::format_iso8601_utc_ns prints, and both parsers must read it back exactly.

#include "auvgrav/io/formats/csv.hpp"
#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/models/time.hpp"
#include "csv_fast_paths.hpp"
#include "fuzz_support.hpp"

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

__extension__ typedef __int128 i128;  // exact reference arithmetic (gcc and clang)

constexpr std::int64_t kMaxSecs = INT64_MAX / 1'000'000'000 - 1;

std::optional<std::int64_t> slow_iso(std::string_view s) {
  try {
    return auvgrav::models::parse_iso8601_utc_ns(s);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

// Exact reference for "[+|-]digits[.digits]" (at least one digit): nullopt when not of that form or when
// the whole seconds exceed the readers' range.
struct Ref {
  bool applies = false;
  std::optional<std::int64_t> t_ns;
};
Ref reference_unix(std::string_view s) {
  Ref r;
  std::size_t i = 0;
  bool neg = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
  i128 secs = 0;
  std::size_t int_digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
    if (secs <= kMaxSecs) secs = secs * 10 + (s[i] - '0');
    ++i;
    ++int_digits;
  }
  i128 tenths_of_ns = 0;  // the fraction in units of 0.1 ns (10 digits)
  std::size_t frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
      if (frac_digits < 10) tenths_of_ns = tenths_of_ns * 10 + (s[i] - '0');
      ++i;
      ++frac_digits;
    }
  }
  if (i != s.size() || int_digits + frac_digits == 0) return r;  // not this grammar
  r.applies = true;
  for (std::size_t k = frac_digits; k < 10; ++k) tenths_of_ns *= 10;
  if (secs > kMaxSecs) return r;
  const i128 ns = secs * 1'000'000'000 + (tenths_of_ns + 5) / 10;
  r.t_ns = static_cast<std::int64_t>(neg ? -ns : ns);
  return r;
}

void check_iso(std::string_view s, auvgrav::io::detail::DateCache& cache) {
  std::int64_t fast = 0, fresh = 0;
  auvgrav::io::detail::DateCache new_cache;
  const bool cached_ok = auvgrav::io::detail::fast_iso_time(s, cache, fast);
  const bool fresh_ok = auvgrav::io::detail::fast_iso_time(s, new_cache, fresh);
  const std::string q = "'" + std::string(s) + "'";
  fuzz::check(cached_ok == fresh_ok && (!cached_ok || fast == fresh), "fast_iso: the date cache changed the result for " + q);
  if (cached_ok) {
    const auto slow = slow_iso(s);
    fuzz::check(slow.has_value(), "fast_iso accepted " + q + ", parse_iso8601_utc_ns refuses it");
    fuzz::check(*slow == fast, "fast_iso and parse_iso8601_utc_ns differ for " + q + ": " + std::to_string(fast) +
                                   " vs " + std::to_string(*slow));
  }
  // The readers' full path (trimmed field → fast ISO, ISO, Unix seconds).
  try {
    const std::int64_t t = auvgrav::io::parse_time_field(s);
    if (cached_ok) fuzz::check(t == fast, "parse_time_field differs from the fast path for " + q);
  } catch (const std::invalid_argument&) {
    fuzz::check(!cached_ok, "parse_time_field refused " + q + ", which the fast path accepts");
  }
  const Ref ref = reference_unix(s);
  if (ref.applies) {
    std::int64_t t = 0;
    const bool ok = auvgrav::io::detail::unix_seconds_time(s, t);
    fuzz::check(ok == ref.t_ns.has_value(), "unix seconds: acceptance differs from the reference for " + q);
    if (ok) fuzz::check(t == *ref.t_ns, "unix seconds: " + q + " read as " + std::to_string(t) + ", reference " +
                                            std::to_string(*ref.t_ns));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auvgrav::io::detail::DateCache cache;
  std::size_t start = 0;
  for (;;) {
    const std::size_t nl = text.find('\n', start);
    check_iso(text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start), cache);
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  if (size >= 8) {
    std::int64_t t = 0;
    std::memcpy(&t, data, 8);
    // The parsers' range is on the whole seconds as printed (floored: 1677-09-21T00:12:44.67Z is
    // -9223372036 s + 0.33 s, outside it, though t / 1e9 truncates to -9223372035).
    const std::int64_t secs = t / 1'000'000'000 - (t % 1'000'000'000 < 0 ? 1 : 0);
    if (secs <= kMaxSecs && secs >= -kMaxSecs) {
      char out[32] = {};
      std::int64_t cached_day = INT64_MIN;
      char cached_date[11] = {};
      const std::size_t n = auvgrav::io::format_time(t, out, cached_day, cached_date);
      const std::string s(out, n);
      fuzz::check(s == auvgrav::models::format_iso8601_utc_ns(t), "format_time and format_iso8601_utc_ns differ: " + s);
      const auto slow = slow_iso(s);
      fuzz::check(slow && *slow == t, "parse_iso8601_utc_ns does not read back " + s);
      std::int64_t fast = 0;
      fuzz::check(auvgrav::io::detail::fast_iso_time(s, cache, fast) && fast == t, "fast_iso does not read back " + s);
    }
  }
  return 0;
}

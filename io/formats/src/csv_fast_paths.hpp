#pragma once
// Private to io/formats (csv_reader.cpp) and the differential fuzz harnesses (tests/fuzz): the CSV readers'
// fast paths, exposed one by one so that a harness can compare each with its slow path
// (models::parse_iso8601_utc_ns, std::from_chars). The readers call the same code.

#include <cstdint>
#include <string_view>

namespace auvgrav::io::detail {

/// The date part of the last ISO time parsed by fast_iso_time (a stream's lines share their date).
struct DateCache {
  char date[10] = {};
  std::int64_t day_s = 0;
  bool valid = false;
};

/// Fast path for "YYYY-MM-DD(T| )hh:mm:ss[.f{1,9}][Z]": true and the time, or false (the caller then asks
/// models::parse_iso8601_utc_ns). Accepts only what that function accepts, with the same value.
bool fast_iso_time(std::string_view s, DateCache& cache, std::int64_t& t_ns);

/// Unix seconds "[+|-]digits[.digits][e…]" as the readers parse them; false when not such a number.
bool unix_seconds_time(std::string_view s, std::int64_t& t_ns);

/// Exact fast path for a plain decimal "[-]d+[.d+]"; false when it does not apply (then std::from_chars).
/// When it returns true, the value is bit for bit the one std::from_chars gives.
bool fast_decimal_number(std::string_view s, double& v);

}  // namespace auvgrav::io::detail

// Differential: the CSV readers' number fast path (io::detail::fast_decimal_number) against std::from_chars.
// Whenever the fast path accepts a text, from_chars must accept all of it and give the same double, bit for
// bit. Fed the input's lines as they are, and decimals printed from the input's bytes read as doubles (at
// 1 to 17 decimals, as loggers write them), which reach the fast path's edges (2^53, 22 decimals) quickly.

#include "csv_fast_paths.hpp"
#include "fuzz_support.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

void check_number(std::string_view s) {
  double fast = 0;
  if (!auvgrav::io::detail::fast_decimal_number(s, fast)) return;
  double slow = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), slow);
  const std::string q = "'" + std::string(s) + "'";
  fuzz::check(r.ec == std::errc() && r.ptr == s.data() + s.size(), "fast_decimal accepted " + q + ", from_chars does not");
  fuzz::check(std::memcmp(&fast, &slow, sizeof fast) == 0, "fast_decimal and from_chars differ for " + q);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  for (;;) {
    const std::size_t nl = text.find('\n', start);
    check_number(text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  for (std::size_t off = 0; off + 9 <= size; off += 9) {
    double x = 0;
    std::memcpy(&x, data + off, 8);
    if (!std::isfinite(x)) continue;
    const int decimals = 1 + data[off + 8] % 17;
    char buf[400];
    const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    if (n > 0 && n < static_cast<int>(sizeof buf)) check_number(std::string_view(buf, static_cast<std::size_t>(n)));
  }
  return 0;
}

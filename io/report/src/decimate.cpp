#include "auvgrav/io/report/decimate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace auvgrav::io {

std::vector<std::size_t> decimate_minmax(std::size_t n, const std::vector<const std::vector<double>*>& ys,
                                         std::size_t max_points) {
  if (max_points < 2) throw std::invalid_argument("decimate_minmax: max_points must be at least 2");
  for (const auto* y : ys) {
    if (!y || y->size() != n) throw std::invalid_argument("decimate_minmax: a series has " +
                                                          std::to_string(y ? y->size() : 0) + " points, not " + std::to_string(n));
  }
  std::vector<std::size_t> out;
  if (n <= max_points) {
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  const std::size_t buckets = max_points / 2;
  out.reserve(buckets * (2 * ys.size() + 1) + 2);
  out.push_back(0);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;  // [lo, hi)
    for (const auto* yp : ys) {
      const auto& y = *yp;
      std::size_t imin = n, imax = n, inan = n;
      for (std::size_t i = lo; i < hi; ++i) {
        if (!std::isfinite(y[i])) {
          if (inan == n) inan = i;
          continue;
        }
        if (imin == n || y[i] < y[imin]) imin = i;
        if (imax == n || y[i] > y[imax]) imax = i;
      }
      for (std::size_t i : {imin, imax, inan})
        if (i != n) out.push_back(i);
    }
  }
  out.push_back(n - 1);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace auvgrav::io

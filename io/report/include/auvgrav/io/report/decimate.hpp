#pragma once
/// @file decimate.hpp
/// Display decimation of long series for the HTML report: min/max per bucket, so spikes stay visible.

#include <cstddef>
#include <vector>

namespace auvgrav::io {

/// Indices (ascending) of the points to draw from series of n points. When n ≤ max_points, all of them.
/// Otherwise the index range is cut into max_points/2 buckets of consecutive points (sizes differ by at
/// most one) and each bucket keeps, for every series in `ys` (each of size n), the index of its minimum
/// and of its maximum finite value, and the first non-finite value if it has one (a gap stays a gap);
/// the first and last points are always kept. With one series the result has at most max_points + 2
/// indices. @throws std::invalid_argument if a series is not of size n or max_points < 2.
std::vector<std::size_t> decimate_minmax(std::size_t n, const std::vector<const std::vector<double>*>& ys,
                                         std::size_t max_points);

}  // namespace auvgrav::io

#pragma once
// Private to io/formats: the check that the files of one stream (CSV or AUVGRAV1 binary) come in time
// order, shared by both readers.

#include "auvgrav/models/time.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace auvgrav::io::detail {

/// At the first sample of a file: throws when it starts before the previous file of the stream ended.
/// @param where the sample's place in its file, e.g. "line 2" or "record 1"
inline void check_file_order(const std::string& kind, bool have_prev, std::int64_t prev_last_t_ns,
                             const std::string& prev_path, std::int64_t t_ns, const std::string& path,
                             const std::string& where) {
  if (!have_prev || t_ns >= prev_last_t_ns) return;
  throw std::runtime_error(kind + " files overlap: '" + path + "' starts at " + models::format_iso8601_utc_ns(t_ns) +
                           " (" + where + "), before '" + prev_path + "' ends at " +
                           models::format_iso8601_utc_ns(prev_last_t_ns) +
                           "; give the files in time order without overlap");
}

}  // namespace auvgrav::io::detail

#pragma once
/// @file track_readers.hpp
/// Gravity tracks in, for crossover analysis (auvgrav::crossovers::Track): one whole track in memory.
///
/// Formats (TrackFormat::kAuto picks by content: the anomaly.csv header, MGD77T by a TAB-separated first
/// line or the .m77t suffix, else delimited):
///   - anomaly.csv (csv.hpp, kAnomalyHeader): time, lat_deg, lon_deg, line_id and the value column, by
///     default anomaly_mgal (`field`: any numeric column, e.g. g_obs_mgal). "nan" or empty = no value.
///   - MGD77T (.m77t, NCEI/GMT): 26 TAB-separated data fields per record. Accepted before the data: the
///     GMT/NCEI layout (line 1 the header field names, line 2 the header record), a line of the 26 data
///     field ids (SURVEY_ID, TIMEZONE, …: auvgrav's own files), or nothing. A line is taken as a data record
///     when it has 26 fields, DATE is 8 digits (or empty) and LAT is a number; any other line after the
///     first two is refused. Time = DATE + TIME (hhmm.mmmm) + TIMEZONE hours (added, to UTC); records
///     without DATE/TIME are refused when others have them. `field` is a GMT name (faa, gobs, eot, depth,
///     twt, mtf1, mtf2, mag, diur, msd) or the MGD77T id (FREEAIR, GRA_OBS, …); default faa. LINEID: an
///     integer, or a text id numbered in order of appearance. Empty fields are nil (NaN).
///   - delimited (e.g. GMT's lon/lat/z .xyg): fields separated by TABs, commas or blanks; lines starting with
///     '#' or '>' (GMT segment headers) skipped; `columns` names the fields in order: lon, lat, value and
///     optionally time (ISO 8601 UTC or Unix seconds), line (integer line id), and "-" to skip a field.
///     Default: lon,lat,value. A first line whose value field is not a number is taken as a header.
///   - anomaly.nc (netcdf_track.hpp; picked by the NetCDF magic): the variables time (seconds since
///     1970-01-01T00:00:00Z, back to ns on the µs it is exact to), lat, lon, line_id, flags and the value
///     variable (`field`, by default anomaly_mgal: any double variable along obs). Values equal to
///     anomaly.csv's within the µs of time. An error names "obs N" and the variable.
/// A malformed line (a field count, a number that does not parse, a latitude outside [−90, 90], a bad time)
/// is refused: std::runtime_error "file:line: field: reason".

#include "auvgrav/crossovers/crossovers.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace auvgrav::io {

enum class TrackFormat { kAuto, kAnomalyCsv, kMgd77t, kDelimited, kNetcdf };

struct TrackReadOptions {
  TrackFormat format = TrackFormat::kAuto;
  std::string field;                 ///< the value column; empty: anomaly_mgal / faa / the "value" column
  std::vector<std::string> columns;  ///< delimited only
  /// anomaly.csv only: a record whose flags share a bit with this mask keeps its position but has no
  /// value (NaN). 0 = use every value.
  std::uint32_t exclude_flags = 0;
};

struct TrackReadInfo {
  TrackFormat format = TrackFormat::kAuto;
  std::string field;                 ///< the column read
  std::uint64_t records = 0;
  std::uint64_t values = 0;          ///< records with a finite value
  std::uint64_t header_lines = 0;    ///< lines taken as headers
  std::uint64_t excluded = 0;        ///< values left out by exclude_flags
};

/// Reads one track. The track's name is the file name without its folder.
/// @throws std::runtime_error "file:line: field: reason" on malformed input; std::invalid_argument for a
///         field or column list that does not fit the format.
crossovers::Track read_track(const std::string& path, const TrackReadOptions& options, TrackReadInfo* info = nullptr);

const char* to_string(TrackFormat f);

/// anomaly.nc's variables along obs, by name (netcdf_track.hpp), for readers that want more than one value
/// (the QC report): time as ns (on the µs it is exact to), every other name as doubles (int variables such
/// as line_id and flags converted; fill values kept: NaN, line_id −1).
/// @throws std::runtime_error naming the file and the variable (missing, not along obs, wrong time units).
struct NetcdfTrackColumns {
  std::vector<std::int64_t> t_ns;
  std::vector<std::vector<double>> values;  ///< in the order of `names`
};
NetcdfTrackColumns read_netcdf_track_columns(const std::string& path, const std::vector<std::string>& names);

}  // namespace auvgrav::io

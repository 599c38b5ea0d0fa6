#pragma once
/// @file track_metadata.hpp
/// What a self-describing track file says about how it was made: the NetCDF track's attributes
/// (io/formats/netcdf_track.hpp) from the processing configuration and the calibration applied.
///   processing_configuration  the resolved configuration, as YAML (write_process_config)
///   processing_<key>          every scalar key of it, dotted path with '_' (processing_filter_length_s):
///                             numbers as numbers, the rest as text; lists as YAML flow text
///   calibration               the calibration applied, as calibration.json writes it
///   calibration_source        where it came from ("fitted to 2 tie(s) …", "given calibration file", "none")
///   calibration_t0, calibration_t_ref_degC, calibration_<p>_value / _sigma / _estimated for p in
///                             b0, b1, c, d, a (mGal, mGal/day, mGal/K, mGal/(K/s), mGal) and tau (day)

#include "auvgrav/drift/calibration.hpp"
#include "auvgrav/io/config/process_config.hpp"
#include "auvgrav/io/formats/netcdf_track.hpp"

#include <cstdint>
#include <string>

namespace auvgrav::io {

NetcdfTrackOptions netcdf_track_options(const ProcessConfig& config, const drift::CalibrationModel& calibration,
                                        const std::string& calibration_source, const std::string& history);

/// Writes anomaly.nc from a finished anomaly.csv (`live` at a clean stop: its CSV is continued across
/// restarts, a NetCDF file is not, so the NetCDF is made once from the whole CSV). Every value is the
/// CSV's, exactly (the CSV holds shortest round-trip decimals of the same doubles). Written as
/// "<nc_path>.partial" and renamed. Returns the points written.
/// @throws std::runtime_error "file:line: reason" on a CSV it cannot read, or naming the NetCDF file.
std::uint64_t write_netcdf_track_from_csv(const std::string& anomaly_csv, const std::string& nc_path,
                                          const NetcdfTrackOptions& options);

}  // namespace auvgrav::io

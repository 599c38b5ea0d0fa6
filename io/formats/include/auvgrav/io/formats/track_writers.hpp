#pragma once
/// @file track_writers.hpp
/// Streaming writers for the engine's output track (engine::TrackPoint): anomaly.csv, anomaly.geojson and
/// anomaly.m77t, and TrackWriterSet, which writes all three into one folder. Memory is bounded: each writer
/// holds a fixed buffer (GeoJSON also a temporary file for the LineString), whatever the track length.
/// The engine works in m/s²; these writers convert to mGal at the edge (auvgrav::mgal_from_mps2, × 1e5).
///
/// anomaly.csv — documented with the other CSV formats in csv.hpp (header kAnomalyHeader).
///
/// anomaly.geojson — RFC 7946: one FeatureCollection of Point features, one per track point, coordinates
///   [lon_deg, lat_deg] (WGS84; no third coordinate: depth below the sea surface is not the ellipsoidal
///   height RFC 7946 asks for, it is the property depth_m), properties time (ISO 8601 UTC, extended
///   format: GIS tools read it as a date-time), time_iso (the same instant in the ISO 8601 basic format,
///   20260315T235940.000000000Z: GIS tools keep it as text, so a Shapefile, whose date fields have no time
///   of day, still has it whole), depth_m, line_id, heading_deg, speed_mps, every term in mGal as in anomaly.csv, sigma_mgal,
///   half_wavelength_m, flags. Non-finite numbers are written as null; a point without a finite position
///   gets a null geometry and is left out of the line.
/// anomaly_track.geojson — the track as one LineString feature (properties name = "track", points,
///   time_start, time_end), written by close(); fewer than two positions give it a null geometry (RFC 7946
///   needs two). Points and line are separate files because a GIS layer (a Shapefile, a GeoPackage table)
///   holds one geometry type: each converts with a bare `ogr2ogr` (tests/io/gis_tools_test.sh).
///
/// anomaly.m77t — MGD77T as GMT's mgd77 tools read it (mgd77list, mgd77info, mgd77convert -Fm; x2sys -Dmgd77):
///   line 1 the 58 header-record field ids (kMgd77tHeaderFields), line 2 the header record, then one data
///   record per point with the 26 data fields (kMgd77tHeader, the field ids; not written as a line: GMT
///   reads every line after the header record as data) TAB-separated, empty = nil; trailing empty fields
///   are kept so every record has 26 columns (tests/data/reference/mgd77/mgd77t_format_fields.tsv).
///   Header record: SURVEY_ID, FORMAT_77 "MGD77T", the Mgd77tOptions text fields, PARAMS_CO "01511"
///   (bathymetry unspecified: CORR_DEPTH holds the vehicle depth; magnetics not surveyed; gravity in the file;
///   seismics not surveyed), PLAT_TYPCO 2 (submersible), DATE_DEP / DATE_ARR the UTC dates of the first and
///   last point, LAT_TOP / LAT_BOTTOM / LON_LEFT / LON_RIGHT the whole degrees that enclose the positions
///   (±90 / ±180 when no point has one; a track across the antimeridian gets −180 / +180), G_FORMU_CO 8
///   "WGS84 Somigliana", GRAV_CORR, ADD_DOC (what CORR_DEPTH holds). DATE_CREAT is the date of the last
///   record unless Mgd77tOptions::creation_date is given: the processing date would make a reprocessing
///   differ byte for byte, and GMT 6.4 misreads an empty DATE_CREAT (it reads past the field). The dates and limits are fixed-width; they are
///   rewritten in place at every flush() and at close() (the line is written at the first point).
///   Data records, what we fill and how:
///     SURVEY_ID   Mgd77tOptions::survey_id          TIMEZONE  0 (times are UTC)
///     DATE        YYYYMMDD (UTC)                     TIME      hhmm.mmmm, time rounded to 1e-4 min (6 ms)
///     LAT, LON    decimal degrees, 6 decimals (LON brought into [−180, 180])
///     POS_TYPE    3 "interpolated": positions are navigation interpolated/filtered to the output epoch
///     NAV_QUALCO  5 "suspect, by originator" where the engine flagged a navigation gap, else nil (we do not
///                 grade the navigation itself)
///     CORR_DEPTH  the vehicle (sensor) depth below the sea surface, m, 3 decimals — not the water depth
///                 (GMT's `depth`); BAT_TYPCO / BAT_CPCO nil
///     GRA_OBS     observed gravity reduced to the sea surface, corrected for Eötvös, drift, thermal error and
///                 tide, mGal:  g_obs + eotvos + free_water + tide − drift − thermal  (= anomaly + gamma_surface)
///     EOTVOS      the Eötvös correction added, mGal
///     FREEAIR     GRA_OBS − theoretical gravity at the sea surface (WGS84 Somigliana) = the track's anomaly,
///                 mGal (a free-water anomaly: the observation is reduced through the water column, the
///                 marine analogue of the free-air anomaly)
///     GRA_QUALCO  1 "good" for an unflagged point (kFlagStatic alone counts as unflagged), else 5 "suspect,
///                 by originator"
///     LINEID      line_id when ≥ 0, else nil
///     other bathymetry and all magnetics fields, POINTID: nil
///   Values use fixed decimals (3 for mGal); a non-finite value is written nil.
///
/// Append / repair (an engine restarting mid-mission, `auvgrav live --resume`): every writer can open its
/// existing file and continue it. Opening for append first cuts the file back to a checkpointed position
/// when one is given (TrackFilePosition: bytes on disk and complete records), then repairs the tail a
/// crash can leave: anomaly.csv and anomaly.m77t drop a partial last line (no newline yet); anomaly.geojson
/// keeps every complete point feature (a line `{"type":"Feature","geometry":…}}`), drops a partial one and
/// the closing LineString feature and brackets (they are written again by close()), and rebuilds the
/// LineString's coordinates from the kept points. What was dropped is counted (TrackRepair). The writers
/// then skip as many points as their file already holds: feed them the whole output sequence again from
/// the first point (the live engine replays its recording through the deterministic causal pipeline) and
/// the file ends up as one uninterrupted run would have written it, byte for byte. A file that does not
/// have the expected header or structure, or is shorter than the checkpoint says, is refused
/// (std::runtime_error naming the path and what is wrong), never overwritten.

#include "auvgrav/engine/track.hpp"
#include "auvgrav/io/formats/csv.hpp"
#include "auvgrav/io/formats/netcdf_track.hpp"
#include "auvgrav/io/formats/staged_file.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace auvgrav::io {

inline constexpr std::string_view kAnomalyHeader =
    "time,lat_deg,lon_deg,depth_m,line_id,heading_deg,speed_mps,g_obs_mgal,kinematic_mgal,eotvos_mgal,"
    "gamma_surface_mgal,free_water_mgal,tide_mgal,drift_mgal,thermal_mgal,anomaly_mgal,sigma_mgal,"
    "half_wavelength_m,flags";

/// The 26 MGD77T data-record field ids, TAB-separated (the order of every data record; not a line of the file).
inline constexpr std::string_view kMgd77tHeader =
    "SURVEY_ID\tTIMEZONE\tDATE\tTIME\tLAT\tLON\tPOS_TYPE\tNAV_QUALCO\tBAT_TTIME\tCORR_DEPTH\tBAT_CPCO\t"
    "BAT_TYPCO\tBAT_QUALCO\tMAG_TOT\tMAG_TOT2\tMAG_RES\tMAG_RESSEN\tMAG_DICORR\tMAG_SDEPTH\tMAG_QUALCO\t"
    "GRA_OBS\tEOTVOS\tFREEAIR\tGRA_QUALCO\tLINEID\tPOINTID";

/// The 58 MGD77T header-record field ids, TAB-separated: line 1 of anomaly.m77t.
inline constexpr std::string_view kMgd77tHeaderFields =
    "SURVEY_ID\tFORMAT_77\tCENTER_ID\tPARAMS_CO\tDATE_CREAT\tINST_SRC\tCOUNTRY\tPLATFORM\tPLAT_TYPCO\tPLAT_TYP\t"
    "CHIEF\tPROJECT\tFUNDING\tDATE_DEP\tPORT_DEP\tDATE_ARR\tPORT_ARR\tNAV_INSTR\tPOS_INFO\tBATH_INSTR\tBATH_ADD\t"
    "MAG_INSTR\tMAG_ADD\tGRAV_INSTR\tGRAV_ADD\tSEIS_INSTR\tSEIS_FRMTS\tLAT_TOP\tLAT_BOTTOM\tLON_LEFT\tLON_RIGHT\t"
    "BATH_DRATE\tBATH_SRATE\tSOUND_VEL\tVDATUM_CO\tBATH_INTRP\tMAG_DRATE\tMAG_SRATE\tMAG_TOWDST\tMAG_SNSDEP\t"
    "MAG_SNSSEP\tM_REFFL_CO\tMAG_REFFLD\tMAG_RF_MTH\tGRAV_DRATE\tGRAV_SRATE\tG_FORMU_CO\tGRAV_FORMU\tG_RFSYS_CO\t"
    "GRAV_RFSYS\tGRAV_CORR\tG_ST_DEP_G\tG_ST_DEP\tG_ST_ARR_G\tG_ST_ARR\tIDS_10_NUM\tIDS_10DEG\tADD_DOC";

namespace detail {
class OutFile;  // buffered FILE* writer (track_writers.cpp)
}

/// Where a track file stands after flush(): its size on disk and the complete points (records) in it.
struct TrackFilePosition {
  std::uint64_t bytes = 0;
  std::uint64_t points = 0;
  bool operator==(const TrackFilePosition& o) const { return bytes == o.bytes && points == o.points; }
};

/// How a writer opens its file.
struct TrackAppend {
  bool append = false;                       ///< false: create (replace); true: continue the existing file
  std::optional<TrackFilePosition> cut_to;   ///< append only: first cut the file back to this position
};

/// What opening for append found and repaired.
struct TrackRepair {
  bool existed = false;           ///< the file was there (else it was created, as without append)
  std::uint64_t points = 0;       ///< complete points kept (the writer skips this many)
  std::uint64_t cut_bytes = 0;    ///< bytes removed back to TrackAppend::cut_to (written after a checkpoint)
  std::uint64_t dropped_bytes = 0;  ///< bytes of a partial last record / GeoJSON tail removed
};

/// anomaly.csv (csv.hpp): one row per point, every term its own column, mGal.
class AnomalyCsvWriter {
 public:
  /// @throws std::runtime_error naming the path if it cannot be created (or, appending, is not an
  ///         anomaly.csv or is shorter than cut_to).
  explicit AnomalyCsvWriter(const std::string& path, const TrackAppend& mode = {});
  ~AnomalyCsvWriter();
  AnomalyCsvWriter(const AnomalyCsvWriter&) = delete;
  AnomalyCsvWriter& operator=(const AnomalyCsvWriter&) = delete;
  void write(const engine::TrackPoint& p);
  /// Hands everything written so far to the OS (and, with sync, to the disk); @returns the position.
  TrackFilePosition flush(bool sync = false);
  /// @throws std::runtime_error on a write error. Idempotent.
  void close();
  const std::string& path() const { return path_; }
  const TrackRepair& repair() const { return repair_; }

 private:
  std::string path_;
  std::unique_ptr<detail::OutFile> out_;
  std::uint64_t points_ = 0, skip_ = 0;
  std::int64_t cached_day_ = INT64_MIN;
  char date_[11] = {};
  TrackRepair repair_;
};

/// anomaly.geojson (see the file comment).
class GeoJsonTrackWriter {
 public:
  /// @throws std::runtime_error naming the path if it (or the temporary file) cannot be created (or,
  ///         appending, is not one of our GeoJSON tracks or is shorter than cut_to).
  /// line_path: where close() writes the track's LineString ("" = nowhere).
  explicit GeoJsonTrackWriter(const std::string& path, const TrackAppend& mode = {}, std::string line_path = {});
  ~GeoJsonTrackWriter();
  GeoJsonTrackWriter(const GeoJsonTrackWriter&) = delete;
  GeoJsonTrackWriter& operator=(const GeoJsonTrackWriter&) = delete;

  void write(const engine::TrackPoint& p);
  /// The points so far (without the LineString tail, which only close() writes); @returns the position.
  TrackFilePosition flush(bool sync = false);
  /// Appends the LineString and closes the collection; @throws std::runtime_error on a write error.
  /// Without close() (the destructor closes and swallows errors) the file is complete too.
  void close();
  const std::string& path() const { return path_; }
  const TrackRepair& repair() const { return repair_; }

 private:
  std::string path_, line_path_;
  std::unique_ptr<detail::OutFile> main_, line_;
  std::uint64_t points_ = 0, line_positions_ = 0, skip_ = 0;
  TrackRepair repair_;
  std::int64_t t_first_ = 0, t_last_ = 0;
  std::int64_t cached_day_ = INT64_MIN;
  char date_[11] = {};
  bool closed_ = false;
};

/// The header record's text fields (each at most the length GMT keeps, no TAB or control character;
/// checked by the writer, which names the field).
struct Mgd77tOptions {
  std::string survey_id = "AUVGRAV";  ///< SURVEY_ID of every record: non-empty, ≤ 8 characters
  std::string creation_date;          ///< DATE_CREAT, YYYYMMDD, or "" (the date of the last record)
  std::string institution;            ///< INST_SRC (≤ 39)
  std::string country;                ///< COUNTRY (≤ 18)
  std::string platform;               ///< PLATFORM, the vehicle's name (≤ 21)
  std::string chief;                  ///< CHIEF (≤ 32)
  std::string project;                ///< PROJECT (≤ 58)
  std::string funding;                ///< FUNDING (≤ 20)
  std::string nav_instrument;         ///< NAV_INSTR (≤ 40)
  std::string grav_instrument = "strap-down triaxial quartz accelerometer";  ///< GRAV_INSTR (≤ 40)
  std::string grav_reference = "";    ///< GRAV_RFSYS (≤ 16); G_RFSYS_CO 9 "other" when set, else nil
  std::string documentation;          ///< ADD_DOC (≤ 78); "" = what CORR_DEPTH holds
};

/// anomaly.m77t (see the file comment).
class Mgd77tWriter {
 public:
  /// @throws std::invalid_argument naming survey_id if it is empty or holds a TAB/control character;
  ///         std::runtime_error naming the path if it cannot be created (or, appending, is not an
  ///         MGD77T file of ours or is shorter than cut_to).
  Mgd77tWriter(const std::string& path, const Mgd77tOptions& options, const TrackAppend& mode = {});
  ~Mgd77tWriter();
  Mgd77tWriter(const Mgd77tWriter&) = delete;
  Mgd77tWriter& operator=(const Mgd77tWriter&) = delete;

  void write(const engine::TrackPoint& p);
  TrackFilePosition flush(bool sync = false);
  void close();
  const std::string& path() const { return path_; }
  const TrackRepair& repair() const { return repair_; }

 private:
  std::string path_;
  std::string survey_id_;
  Mgd77tOptions options_;
  std::unique_ptr<detail::OutFile> out_;
  std::uint64_t points_ = 0, skip_ = 0;
  TrackRepair repair_;
  std::int64_t cached_day_ = INT64_MIN;
  char date_[8] = {};
  // The header record (line 2): written at the first point, its dates and limits rewritten in place.
  std::uint64_t header_at_ = 0;   // offset of line 2
  bool header_written_ = false;   // line 2 is in the file (or the buffer)
  std::int64_t t_first_ = 0, t_last_ = 0;
  bool any_point_ = false, any_position_ = false;
  double lat_min_ = 0, lat_max_ = 0, lon_min_ = 0, lon_max_ = 0;
  std::string header_record() const;
  void rewrite_header();
};

/// The positions of the three files of a TrackWriterSet (a checkpoint).
struct TrackSetPosition {
  TrackFilePosition csv, geojson, m77t;
};

struct TrackWriterOptions {
  Mgd77tOptions mgd77t;
  bool append = false;                     ///< continue the existing files (see the file comment)
  std::optional<TrackSetPosition> cut_to;  ///< append only: cut each file back to this position first
  /// Write each file as "<name>.partial" (StagedFile) and rename the three only in commit(): a run that
  /// fails or is killed leaves no track under the final names. Not with append.
  bool staged = false;
  /// Also write anomaly.nc (netcdf_track.hpp). Not with append (a NetCDF file is not continued).
  std::optional<NetcdfTrackOptions> netcdf;
};

/// anomaly.csv, anomaly.geojson (+ anomaly_track.geojson at close) and anomaly.m77t in one folder (created if needed, files replaced unless
/// options.append; with options.staged, written under ".partial" names until commit()).
class TrackWriterSet {
 public:
  /// @throws std::runtime_error naming the folder or file that cannot be created or continued.
  explicit TrackWriterSet(const std::string& out_dir, const TrackWriterOptions& options = {});
  /// Every point of the sequence, from the first; each writer skips the points its file already held.
  void write(const engine::TrackPoint& p);
  /// flush() of all three. @throws std::runtime_error on a write error.
  TrackSetPosition flush(bool sync = false);
  /// Closes all three (all are attempted); rethrows the first error.
  void close();
  /// options.staged: close(), then rename the three files to their final names (CSV, GeoJSON, MGD77T).
  /// Without staging: close(). @throws std::runtime_error on a write or rename error.
  void commit();
  /// With options.netcdf: global attributes of anomaly.nc to (re)write at close (NetcdfTrackWriter).
  void set_netcdf_attributes_at_close(std::vector<std::pair<std::string, std::variant<double, std::string>>> a);
  /// Points handed to write() (including the ones skipped).
  std::uint64_t points() const { return points_; }
  /// The repair of each file when appending.
  const TrackRepair& csv_repair() const { return csv_.repair(); }
  const TrackRepair& geojson_repair() const { return geojson_.repair(); }
  const TrackRepair& mgd77t_repair() const { return m77t_.repair(); }
  const std::string& csv_path() const { return csv_.path(); }
  const std::string& geojson_path() const { return geojson_.path(); }
  const std::string& mgd77t_path() const { return m77t_.path(); }

 private:
  std::vector<StagedFile> staged_;  // before the writers: made first, removed (if not committed) after them
  AnomalyCsvWriter csv_;
  GeoJsonTrackWriter geojson_;
  Mgd77tWriter m77t_;
  std::unique_ptr<NetcdfTrackWriter> netcdf_;
  std::uint64_t points_ = 0;
};

}  // namespace auvgrav::io

#pragma once
/// @file crossovers.hpp
/// Crossover analysis of gravity tracks: where two track segments cross, the two values interpolated to
/// the crossing should agree; their difference is the crossover error (COE). Then a least-squares
/// adjustment of per-line (or per-track) biases and, optionally, per-mission linear drifts from the COEs.
///
/// Pure computation on tracks in memory (no files: the readers are in io/formats/track_readers.hpp).
///
/// Conventions (GMT x2sys, Wessel 2010, Computers & Geosciences 36, 348–354):
///   - COE = value on track 1 − value on track 2; mean = (value 1 + value 2) / 2. For an external crossing
///     track 1 is the one given first; for an internal one, the segment whose southern end is further south
///     (the earlier one on a tie): the order x2sys_cross -Qi reports them in (it visits segments sorted by
///     their minimum latitude; checked against GMT 6.4 in tests/gmt).
///   - Crossings are found between straight segments in (lon, lat) degrees (x2sys_cross -D: no polar
///     projection), longitudes taken modulo 360° (a segment across ±180° is unwrapped; two tracks are
///     compared with whichever 360° shift makes them overlap).
///   - Each track's crossing is a fractional record index i + f: its time and along-track distance are
///     interpolated linearly in f; heading (azimuth from record i to i+1, clockwise from north) and speed
///     (segment distance / segment time) are those of the segment.
///   - The value is interpolated in time (in record number when the track has no time) from up to
///     `window` valid (finite) records on each side of the crossing: linear uses the nearest valid record on
///     each side, Akima the Akima (1970) spline through all of them (linear when fewer than 4).
///   - Gaps (x2sys_init -Wd / -Wt): a crossing is dropped when the distance (time) from it to the nearest
///     valid record on either side exceeds max_gap_m (max_gap_s).
///   - Internal crossings skip adjacent segments (they share a record).
///
/// Detection uses a uniform grid over (lon mod 360, lat): every segment is entered in the cells its
/// bounding box covers; only pairs of segments that share a cell are tested, and a crossing is reported only
/// by the cell that holds the crossing point, so it is reported once. Memory is O(records + cell entries).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace auvgrav::crossovers {

inline constexpr std::int64_t kNoLine = -1;

/// One track: parallel arrays, one entry per record, in record order.
struct Track {
  std::string name;                  ///< shown in outputs (file name)
  std::string mission;               ///< drift group (--adjust bias+drift): defaults to name when empty
  std::vector<double> lon_deg;       ///< any range; unwrapped internally
  std::vector<double> lat_deg;
  std::vector<std::int64_t> t_ns;    ///< empty: no time (values interpolated in record number)
  std::vector<double> value;         ///< the field (mGal); NaN = no value at this record
  std::vector<std::int64_t> line_id; ///< empty or kNoLine: no line ids
  std::size_t size() const { return lat_deg.size(); }
  bool has_time() const { return !t_ns.empty(); }
  std::int64_t line_at(std::size_t i) const { return line_id.empty() ? kNoLine : line_id[i]; }
};

enum class Kind { kInternal, kExternal, kBoth };
enum class Interp { kLinear, kAkima };

struct DetectOptions {
  Kind kind = Kind::kBoth;
  Interp interp = Interp::kLinear;
  int window = 3;  ///< valid records used on each side (x2sys_cross -W)
  double max_gap_m = std::numeric_limits<double>::infinity();
  double max_gap_s = std::numeric_limits<double>::infinity();
  /// Grid cell size in degrees; 0 = chosen from the data (about 4 median segment lengths, and no more
  /// cells than segments).
  double cell_deg = 0.0;
};

struct Crossing {
  std::uint32_t track[2] = {0, 0};  ///< index into the tracks
  double node[2] = {0, 0};          ///< fractional record index of the crossing on each track
  std::int64_t line[2] = {kNoLine, kNoLine};
  std::int64_t t_ns[2] = {0, 0};    ///< valid when the track has time
  double lon_deg = 0, lat_deg = 0;  ///< lon in [−180, 180)
  double dist_m[2] = {0, 0};        ///< along-track distance from the track's first record
  double heading_deg[2] = {0, 0};   ///< [0, 360)
  double speed_mps[2] = {0, 0};     ///< NaN without time
  double value[2] = {0, 0};
  double coe = 0;                   ///< value[0] − value[1]
  double mean = 0;
};

struct DetectStats {
  std::uint64_t segments = 0;
  std::uint64_t cell_entries = 0;
  std::uint64_t pairs_tested = 0;
  std::uint64_t intersections = 0;      ///< geometric crossings found
  std::uint64_t dropped_gap = 0;        ///< refused by max_gap_m / max_gap_s
  std::uint64_t dropped_no_value = 0;   ///< no valid record on one side
  double cell_deg = 0;
};

/// All crossings, sorted by (track 1, track 2, the earlier of the two nodes).
/// @throws std::invalid_argument naming the track and record when arrays differ in length, a latitude
///         is outside [−90, 90] or not finite, or times run backwards.
std::vector<Crossing> find_crossings(const std::vector<Track>& tracks, const DetectOptions& options,
                                     DetectStats* stats = nullptr);

/// Line ids from the track's shape, for tracks that carry none: a new line starts wherever the course
/// (azimuth between records ~min_length_m/10 apart) turns by more than max_turn_deg from the line's
/// initial course; runs shorter than min_length_m (turns, transits between lines) get kNoLine. Ids are 0, 1, …
/// in order. @returns the number of lines.
std::size_t assign_lines_by_course(Track& track, double max_turn_deg = 30.0, double min_length_m = 500.0);

/// Interpolates y(x) at u from n points (x strictly increasing): linear between the bracketing points, or
/// Akima's spline (linear when n < 4). Exposed for tests.
double interpolate(const double* x, const double* y, int n, double u, Interp mode);

// ---------------------------------------------------------------------------------------------------
// Adjustment

enum class Unit { kLine, kTrack };          ///< what carries a bias
enum class Model { kNone, kBias, kBiasDrift };

struct AdjustOptions {
  Model model = Model::kBias;
  Unit unit = Unit::kLine;                ///< kLine needs line ids; records without one use the track
  /// Robust (Huber) threshold in units of the residuals' robust σ (1.4826 × median |residual|); <= 0:
  /// plain least squares.
  double huber_k = 1.345;
  int max_iterations = 20;                ///< IRLS iterations
  /// Known ties: a unit (line "TRACK:LINE" or track name) whose correction is fixed. When empty the datum
  /// is Σ biases = 0 (and Σ drifts = 0).
  std::vector<std::pair<std::string, double>> fixed_bias_mgal;
  /// Reference tracks (e.g. missions tied to a gravity station): in each connected group without a fixed
  /// unit, the datum is Σ b = 0 over the units of these tracks (over all the group's units when none of
  /// them is in the group, or when this is empty). With kBiasDrift their missions' drift is held at 0:
  /// a mission tied at both ends is the reference in time as well.
  std::vector<std::uint32_t> datum_tracks;
};

struct Correction {
  std::string unit;           ///< "track" or "track:line"
  std::uint32_t track = 0;
  std::int64_t line = kNoLine;
  double bias_mgal = 0, bias_sigma_mgal = 0;  ///< correction ADDED to the values
  std::uint64_t crossings = 0;
};

struct DriftCorrection {
  std::string mission;
  double drift_mgal_per_day = 0, drift_sigma_mgal_per_day = 0;  ///< added: drift · (t − t_ref)
  std::int64_t t_ref_ns = 0;                                     ///< mission's mean crossing time
};

struct AdjustResult {
  std::vector<Correction> biases;
  std::vector<DriftCorrection> drifts;
  std::vector<double> coe_after;       ///< per crossing, after the corrections
  std::vector<double> weight;          ///< final robust weight per crossing (1 = inlier)
  double coe_rms_before = 0, coe_rms_after = 0, sigma0 = 0;
  std::uint64_t downweighted = 0;      ///< crossings with weight < 0.5
  int iterations = 0;
  std::vector<std::string> unobservable;  ///< units with no crossing (correction 0, not estimated)
};

/// The correction (mGal, added) for record i of a track, from an adjustment.
class CorrectionModel {
 public:
  CorrectionModel(const std::vector<Track>& tracks, const AdjustResult& result, const AdjustOptions& options);
  double at(std::uint32_t track, std::size_t record) const;
  double sigma_at(std::uint32_t track, std::size_t record) const;

 private:
  const std::vector<Track>* tracks_;
  const AdjustResult* result_;
  Unit unit_;
  std::vector<std::vector<std::pair<std::int64_t, std::size_t>>> bias_index_;  // per track: line → bias
  std::vector<int> drift_index_;  // per track
};

/// Fits the corrections to the crossings (Eigen sparse least squares on the normal equations, Huber IRLS,
/// 1σ from the inverse normal matrix scaled by the a-posteriori variance of unit weight).
/// @throws std::invalid_argument when there are no crossings, a fixed unit is unknown, or a drift is
///         asked for tracks without time.
AdjustResult adjust(const std::vector<Track>& tracks, const std::vector<Crossing>& crossings,
                    const AdjustOptions& options);

/// Unit name of a record (for outputs).
std::string unit_name(const Track& track, std::int64_t line, Unit unit);

}  // namespace auvgrav::crossovers

#pragma once
/// @file input_profile_file.hpp
/// Input profiles as strict YAML files (io/formats/input_profile.hpp; README "Real loggers' files"; shipped ones in
/// io/formats/profiles/). Unknown or duplicate keys, YAML 1.1 leniency ("yes", quoted numbers) and
/// inconsistent settings are refused as ScenarioError "file:line: key: message".
///
///   stream: nav                       # triax | nav (required)
///   description: "..."                # free text (the layout's source)
///   delimiter: ","                    # each character a separator, or "whitespace"; default ","
///   names: [a, b, c]                  # the file has no header line: its fields in order
///   skip_lines: 0                     # lines before the header or data
///   comment: "#"                      # lines starting with it are ignored
///   sentence: "$VNINS"                # only lines whose first field is this
///   checksum: none                    # none | nmea | novatel_crc32 (verified, removed) | strip (removed unverified)
///   time: {format: gps_week_seconds, column: tow, week_column: week, leap_seconds: 18}
///         # format: auto | iso | unix | gps_week_seconds | strftime (with pattern: "%Y-%m-%d %H:%M:%S")
///   velocity_frame: enu               # nav: enu | ned (ned maps v_down_mps)
///   sensor_frame: rfu                 # triax: rfu (ours) | frd
///   angles: deg                       # nav: deg | rad
///   columns:                          # our column: FILE_COLUMN, an expression (ACCX*1e-5, TEMP[K]) or
///     ax_mps2: {column: ACCX, scale: 1.0e-5, offset: 0}   # a map with column and scale / unit / offset
///     temp_degC: {column: T, unit: K}

#include "auvgrav/io/formats/input_profile.hpp"

#include <string>

namespace auvgrav::io {

/// Reads and validates a profile file. @throws ScenarioError (file, line, key) or std::invalid_argument.
InputProfile load_input_profile(const std::string& path);
/// The same from YAML text; `name` names it in messages.
InputProfile parse_input_profile(const std::string& yaml_text, const std::string& name);

/// Applies `--column [STREAM:]OURS=EXPR` to the profiles of a run: the stream is the prefix, or the only
/// stream that has OURS (`time` needs the prefix; time is set in a profile's time: section). A stream
/// without a profile gets the default one (the native CSV dialect) named "--column".
/// @throws std::invalid_argument naming the option.
void apply_column_option(const std::string& option, InputProfile& triax, InputProfile& nav);

}  // namespace auvgrav::io

#pragma once
/// @file binary.hpp
/// auvgrav's binary sample format — the fast input path — and the factories that open an input stream
/// as CSV or binary by looking at the file's first bytes.
///
/// File layout, version 1 (every integer little-endian; every double an IEEE 754 binary64 whose bit
/// pattern is stored as a little-endian uint64; fields written one by one, never a struct image, so the
/// files are the same on every compiler and host):
///
///   offset  size  field
///        0     8  magic "AUVGRAV1" (ASCII, no terminator)
///        8     1  record type: 1 = triax, 2 = nav
///        9     1  format version: 1
///       10     2  record size in bytes (uint16): 56 for triax, 84 for nav; checked by the readers
///       12     4  reserved, written 0, ignored on reading
///       16     …  records back to back, no padding, no trailer (a file may grow while being written)
///
///   triax record (56 bytes):  i64 t_ns | f64 ax_mps2 | f64 ay_mps2 | f64 az_mps2 | f64 v_mps2 | f64 temp_degC |
///                             u32 seq | u32 status
///   nav record (84 bytes):    i64 t_ns | f64 lat_deg | f64 lon_deg | f64 depth_m | f64 v_east_mps |
///                             f64 v_north_mps | f64 v_up_mps | f64 heading_deg | f64 pitch_deg | f64 roll_deg |
///                             u32 quality
///   Units and meanings as TriaxSample / NavSample (models/samples.hpp) and csv.hpp.
///
/// Readers behave as the CSV readers (csv_reader.hpp): streaming with one fixed buffer, all files checked at
/// construction (cannot open, wrong magic, wrong record type, unknown version or record size → throw naming
/// the file), records with a non-finite double counted as BadLine::kNonFinite and skipped (as a CSV "nan"
/// would be), a file ending inside a record counted as BadLine::kTruncatedRecord, overlapping files refused.
/// ReaderStats::lines_read counts records; messages read "file:record N (byte B): reason".

#include "auvgrav/io/formats/csv_reader.hpp"
#include "auvgrav/models/samples.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace auvgrav::io {

inline constexpr std::string_view kBinaryMagic = "AUVGRAV1";
inline constexpr std::uint8_t kBinaryVersion = 1;
inline constexpr std::size_t kBinaryHeaderSize = 16;
inline constexpr std::size_t kBinaryTriaxRecordSize = 56;
inline constexpr std::size_t kBinaryNavRecordSize = 84;

enum class BinaryRecordType : std::uint8_t { kTriax = 1, kNav = 2 };

/// Writes samples of one type to a new binary file (buffered).
class BinaryWriter {
 public:
  /// @throws std::runtime_error naming the path if it cannot be created.
  BinaryWriter(const std::string& path, BinaryRecordType type);
  ~BinaryWriter();
  BinaryWriter(const BinaryWriter&) = delete;
  BinaryWriter& operator=(const BinaryWriter&) = delete;

  /// @throws std::logic_error when the sample type is not the file's (programmer error).
  void write(const TriaxSample& s);
  void write(const NavSample& s);
  /// Flushes and closes; @throws std::runtime_error on a write error (disk full…). Idempotent.
  void close();
  const std::string& path() const { return path_; }

 private:
  void flush_if_full(std::size_t need);
  std::string path_;
  BinaryRecordType type_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<unsigned char[]> buf_;
  std::size_t len_ = 0;
};

/// Binary triax stream (one or more files, in order).
class BinaryTriaxReader final : public TriaxSource {
 public:
  explicit BinaryTriaxReader(std::vector<std::string> paths);
  ~BinaryTriaxReader() override;
  BinaryTriaxReader(const BinaryTriaxReader&) = delete;
  BinaryTriaxReader& operator=(const BinaryTriaxReader&) = delete;
  bool next(TriaxSample& out) override;
  const ReaderStats& stats() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Binary navigation stream.
class BinaryNavReader final : public NavSource {
 public:
  explicit BinaryNavReader(std::vector<std::string> paths);
  ~BinaryNavReader() override;
  BinaryNavReader(const BinaryNavReader&) = delete;
  BinaryNavReader& operator=(const BinaryNavReader&) = delete;
  bool next(NavSample& out) override;
  const ReaderStats& stats() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when the file starts with kBinaryMagic. @throws std::runtime_error naming the file if it cannot be
/// opened.
bool is_binary_file(const std::string& path);

/// Opens a triax stream: binary readers when the files start with kBinaryMagic, else the CSV reader with
/// the column map (which binary input does not need and ignores). All files of one stream must be of one
/// kind: a mix throws naming the odd file.
std::unique_ptr<TriaxSource> open_triax(const std::vector<std::string>& paths, const ColumnMap& map = {});
std::unique_ptr<NavSource> open_nav(const std::vector<std::string>& paths, const ColumnMap& map = {});

}  // namespace auvgrav::io

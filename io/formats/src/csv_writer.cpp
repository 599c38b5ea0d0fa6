#include "auvgrav/io/formats/csv.hpp"

#include "auvgrav/models/time.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace auvgrav::io {
namespace {
constexpr std::size_t kBufSize = 1 << 20;
constexpr std::int64_t kNsPerDay = 86400LL * 1'000'000'000LL;

void two(char* p, std::int64_t v) {
  p[0] = static_cast<char>('0' + v / 10);
  p[1] = static_cast<char>('0' + v % 10);
}
}  // namespace

std::size_t format_time(std::int64_t t_ns, char* out, std::int64_t& cached_day, char* cached_date) {
  std::int64_t day = t_ns / kNsPerDay;
  std::int64_t rem = t_ns % kNsPerDay;
  if (rem < 0) {
    rem += kNsPerDay;
    --day;
  }
  if (day != cached_day) {
    const std::string s = models::format_iso8601_utc_ns(day * kNsPerDay);  // YYYY-MM-DDT...
    std::memcpy(cached_date, s.data(), 10);
    cached_day = day;
  }
  std::memcpy(out, cached_date, 10);
  out[10] = 'T';
  const std::int64_t secs = rem / 1'000'000'000LL;
  std::int64_t ns = rem % 1'000'000'000LL;
  two(out + 11, secs / 3600);
  out[13] = ':';
  two(out + 14, (secs / 60) % 60);
  out[16] = ':';
  two(out + 17, secs % 60);
  out[19] = '.';
  for (int i = 28; i >= 20; --i) {
    out[i] = static_cast<char>('0' + ns % 10);
    ns /= 10;
  }
  out[29] = 'Z';
  return 30;
}

CsvWriter::CsvWriter(const std::string& path, std::string_view header) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot open '" + path + "' for writing");
  buf_ = static_cast<char*>(std::malloc(kBufSize));
  if (!buf_) throw std::bad_alloc();
  std::memcpy(buf_, header.data(), header.size());
  len_ = header.size();
  buf_[len_++] = '\n';
}

CsvWriter::~CsvWriter() {
  try {
    close();
  } catch (...) {
  }
  std::free(buf_);
}

void CsvWriter::reserve(std::size_t n) {
  if (len_ + n > kBufSize) {
    if (std::fwrite(buf_, 1, len_, file_) != len_) throw std::runtime_error("write error on '" + path_ + "'");
    len_ = 0;
  }
}

void CsvWriter::sep() {
  if (!first_) buf_[len_++] = ',';
  first_ = false;
}

CsvWriter& CsvWriter::time(std::int64_t t_ns) {
  reserve(40);
  sep();
  len_ += format_time(t_ns, buf_ + len_, cached_day_, date_);
  return *this;
}

CsvWriter& CsvWriter::num(double v) {
  reserve(40);
  sep();
  const auto r = std::to_chars(buf_ + len_, buf_ + len_ + 32, v);
  len_ = static_cast<std::size_t>(r.ptr - buf_);
  return *this;
}

CsvWriter& CsvWriter::integer(std::int64_t v) {
  reserve(40);
  sep();
  const auto r = std::to_chars(buf_ + len_, buf_ + len_ + 24, v);
  len_ = static_cast<std::size_t>(r.ptr - buf_);
  return *this;
}

void CsvWriter::end_row() {
  reserve(2);
  buf_[len_++] = '\n';
  first_ = true;
}

void CsvWriter::close() {
  if (!file_) return;
  const bool ok = std::fwrite(buf_, 1, len_, file_) == len_;
  len_ = 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw std::runtime_error("write error on '" + path_ + "'");
}

}  // namespace auvgrav::io

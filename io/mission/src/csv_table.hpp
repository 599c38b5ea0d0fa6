#pragma once
// Private to io/mission: a streaming reader of named columns of our own CSV outputs (truth.csv,
// anomaly.csv, triax.csv), used by the evaluation and the scenario runner's tilt and gravity-vector
// metrics. Column 0 of `wanted` is a time column (ISO 8601 or Unix seconds); errors name file and line.

#include "auvgrav/io/formats/csv_reader.hpp"

#include <charconv>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace auvgrav::io::detail {

class Table {
 public:
  Table(const std::string& path, std::vector<std::string> wanted) : path_(path), in_(path) {
    if (!in_) throw std::runtime_error("cannot open '" + path + "'");
    std::string header;
    if (!std::getline(in_, header)) throw std::runtime_error("'" + path + "' is empty (no header line)");
    std::unordered_map<std::string, std::size_t> pos;
    std::size_t i = 0;
    for (std::string_view f : split(header)) pos.emplace(std::string(f), i++);
    for (const auto& w : wanted) {
      auto it = pos.find(w);
      if (it == pos.end()) throw std::runtime_error("'" + path + "' has no column '" + w + "' (header: " + header + ")");
      idx_.push_back(it->second);
    }
  }
  /// Next row: values of the wanted columns (time columns as ns in `time_ns` for column 0).
  bool next(std::vector<double>& values, std::int64_t& time_ns) {
    if (!std::getline(in_, line_)) return false;
    ++line_no_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    if (line_.empty()) return next(values, time_ns);
    fields_ = split(line_);
    values.resize(idx_.size());
    for (std::size_t k = 0; k < idx_.size(); ++k) {
      if (idx_[k] >= fields_.size()) fail("too few fields");
      const std::string_view f = fields_[idx_[k]];
      if (k == 0) {
        try {
          time_ns = parse_time_field(f);
        } catch (const std::exception& e) {
          fail(e.what());
        }
        continue;
      }
      double v = 0;
      const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size()) fail("not a number: '" + std::string(f) + "'");
      values[k] = v;
    }
    return true;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line_no_ + 1) + ": " + why);
  }
  static std::vector<std::string_view> split(std::string_view s) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (true) {
      const std::size_t c = s.find(',', start);
      out.push_back(s.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
      if (c == std::string_view::npos) break;
      start = c + 1;
    }
    return out;
  }
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::vector<std::size_t> idx_;
  std::vector<std::string_view> fields_;
  std::size_t line_no_ = 0;
};

}  // namespace auvgrav::io::detail

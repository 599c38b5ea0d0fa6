#include "cli/report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>

namespace auvgrav::cli {

void Report::add(std::string key, double value, std::string unit) {
  fields_.push_back({std::move(key), value, std::move(unit)});
}
void Report::add(std::string key, std::string value) { fields_.push_back({std::move(key), std::move(value), {}}); }
void Report::add(std::string key, std::vector<double> values, std::string unit) {
  fields_.push_back({std::move(key), std::move(values), std::move(unit)});
}

namespace {
std::string format_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}
}  // namespace

void Report::print(std::ostream& out, bool json) const {
  if (json) {
    // Counts and other whole numbers come out as JSON integers (14417, not 14417.0); a key given twice
    // (one per warning) gets _2, _3, … so that nothing is overwritten.
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& f : fields_) {
      std::string key = f.key;
      for (int n = 2; j.contains(key); ++n) key = f.key + "_" + std::to_string(n);
      if (const auto* d = std::get_if<double>(&f.value)) {
        if (std::isfinite(*d) && *d == std::floor(*d) && std::fabs(*d) < 9.0e15) {
          j[key] = static_cast<std::int64_t>(*d);
        } else {
          j[key] = *d;
        }
      } else {
        std::visit([&](const auto& v) { j[key] = v; }, f.value);
      }
    }
    out << j.dump() << '\n';
    return;
  }
  std::size_t width = 0;
  for (const auto& f : fields_) width = std::max(width, f.key.size());
  for (const auto& f : fields_) {
    out << f.key << std::string(width - f.key.size() + 2, ' ');
    if (const auto* d = std::get_if<double>(&f.value)) {
      out << format_number(*d);
    } else if (const auto* s = std::get_if<std::string>(&f.value)) {
      out << *s;
    } else {
      const auto& vs = std::get<std::vector<double>>(f.value);
      for (std::size_t i = 0; i < vs.size(); ++i) out << (i ? " " : "") << format_number(vs[i]);
    }
    if (!f.unit.empty()) out << ' ' << f.unit;
    out << '\n';
  }
}

}  // namespace auvgrav::cli

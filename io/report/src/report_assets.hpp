#pragma once
// Private to io/report: the vendored libraries and our report script and style, as text, generated at
// build time from the Debian packages' files by cmake/embed-report-assets.cmake (io/CMakeLists.txt).

namespace auvgrav::io::report_assets {
extern const char* const chartjs;       ///< Chart.js (libjs-chart.js: chart.min.js)
extern const char* const chartjs_source;
extern const char* const leaflet_js;    ///< Leaflet (libjs-leaflet: leaflet.min.js)
extern const char* const leaflet_js_source;
extern const char* const leaflet_css;
extern const char* const leaflet_css_source;
extern const char* const report_js;     ///< io/report/assets/report.js
extern const char* const report_js_source;
extern const char* const report_css;    ///< io/report/assets/report.css
extern const char* const report_css_source;
}  // namespace auvgrav::io::report_assets

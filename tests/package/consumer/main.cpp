// Uses the installed auvgrav: normal gravity at the equator against the published WGS84 value
// (NIMA TR8350.2: 9.7803253359 m/s², tests/data/reference/normal_gravity), and a track written with
// io::TrackWriterSet into argv[1] (four files, the CSV with a header and one row).
#include <auvgrav/engine/track.hpp>
#include <auvgrav/io/formats/track_writers.hpp>
#include <auvgrav/models/normal_gravity.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const double g = auvgrav::models::NormalGravity::WGS84().gamma_surface_mps2(0.0);
  if (std::fabs(g - 9.7803253359) > 1e-9) {
    std::printf("gamma at the equator %.10f, expected 9.7803253359\n", g);
    return 1;
  }
  auvgrav::engine::TrackPoint p;
  p.t_ns = 1'700'000'000'000'000'000;
  p.lat_deg = 10;
  p.lon_deg = 20;
  {
    auvgrav::io::TrackWriterSet set(argv[1]);
    set.write(p);
    set.close();
  }
  std::ifstream in(std::string(argv[1]) + "/anomaly.csv");
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  if (lines != 2) {
    std::printf("anomaly.csv has %d lines, expected 2\n", lines);
    return 1;
  }
  std::printf("consumer: gamma_equator %.10f m/s^2, track written\n", g);
  return 0;
}

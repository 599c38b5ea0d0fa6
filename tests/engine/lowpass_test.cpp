// The engine's streaming FIR low-pass (engine/lowpass.hpp): design figures against closed forms and
// Harris (1978), DC gain, pass/stop-band behaviour against the design's own response, zero phase at the
// window centre and the causal delay on a ramp, the seed's minute means bit for bit, decimation grid,
// gaps and time going backwards, edge outputs, per-channel missing values, flag propagation, the
// ready-output ring and no allocation per sample.
#include "auvgrav/engine/lowpass.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <vector>

#include "auvgrav/engine/track.hpp"
#include "auvgrav/models/conventions.hpp"

// Count every allocation made through the global operator new (the filter must make none per sample).
// GCC pairs its built-in knowledge of `new` with the inlined free() below and warns of a mismatch; the
// pair is consistent (malloc/free throughout), so that one warning is off in this file.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace auvgrav::engine;
using auvgrav::kNsPerSecond;
using auvgrav::kPi;

namespace {

constexpr std::int64_t kT0 = 1'700'000'000LL * kNsPerSecond;  // 2023-11-14T22:13:20Z, a whole minute + 20 s

struct Out {
  std::int64_t t_ns, t_first_ns, t_last_ns;
  std::uint32_t flags;
  std::size_t support;
  double weight;
  std::vector<double> v;
  std::vector<std::size_t> sup;
};

void drain(LowPassFilter& f, std::vector<Out>& outs) {
  LowPassOutput o;
  while (f.pop(o)) {
    Out r{o.t_ns, o.t_first_ns, o.t_last_ns, o.flags, o.support, o.weight, {}, {}};
    r.v.assign(o.values, o.values + f.channels());
    r.sup.assign(o.channel_support, o.channel_support + f.channels());
    outs.push_back(std::move(r));
  }
}

// Runs n samples at times t0 + i·dt through f; x(i, c) gives the values. Flushes at the end.
template <typename Gen>
std::vector<Out> run(LowPassFilter& f, std::int64_t t0, std::int64_t dt_ns, int n, Gen x, bool flush = true) {
  std::vector<Out> outs;
  std::vector<double> v(f.channels());
  for (int i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < f.channels(); ++c) v[c] = x(i, c);
    f.push(t0 + i * dt_ns, v.data());
    drain(f, outs);
  }
  if (flush) {
    f.flush();
    drain(f, outs);
  }
  return outs;
}

double seconds(std::int64_t t_ns) { return static_cast<double>(t_ns - kT0) * 1e-9; }

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Design

// Measured figures, tabulated (the engine's presets). Expected ranges from an independent brute-force scan
// of |A(f)| at 1e-5 Hz steps (a throwaway program summing the taps directly, not kept): Blackman f_c = 1/L: −3 dB
// 0.965/L (60 s), 0.957/L (300 s); −6 dB 1.354/L, 1.344/L; first null 4.08/L, 4.02/L; stopband 76.8, 77.0 dB. The
// design's own figures must also satisfy their definitions to 1e-9.
TEST(LowPassDesign, MeasuredFiguresOfThePresets) {
  struct Case {
    LowPassKind kind;
    double length_s, dt_s;
    std::size_t taps;
    double f3_L_lo, f3_L_hi, f6_L_lo, f6_L_hi, null_L_lo, null_L_hi, atten_lo, atten_hi;
  };
  const Case cases[] = {
      {LowPassKind::kBlackman, 60, 1.0, 60, 0.960, 0.970, 1.350, 1.360, 4.0, 4.2, 76.0, 77.5},
      {LowPassKind::kBlackman, 300, 1.0, 300, 0.952, 0.962, 1.339, 1.349, 3.95, 4.1, 76.0, 77.5},
      {LowPassKind::kBlackman, 300, 0.05, 6000, 0.950, 0.962, 1.337, 1.349, 3.95, 4.1, 76.0, 77.5},
      {LowPassKind::kBoxcar, 60, 1.0, 60, 0.440, 0.446, 0.600, 0.606, 0.999, 1.001, 13.2, 13.3},
      {LowPassKind::kBoxcar, 300, 1.0, 300, 0.440, 0.446, 0.600, 0.606, 0.999, 1.001, 13.2, 13.3},
  };
  for (const auto& c : cases) {
    const LowPassDesign d(c.kind, c.length_s, c.dt_s);
    const double L = d.length_s();
    SCOPED_TRACE(std::string(c.kind == LowPassKind::kBoxcar ? "boxcar " : "blackman ") + std::to_string(L) + " s at " +
                 std::to_string(c.dt_s) + " s");
    EXPECT_EQ(d.num_taps(), c.taps);
    EXPECT_DOUBLE_EQ(L, c.length_s);
    EXPECT_NEAR(d.delay_s(), 0.5 * (static_cast<double>(c.taps) - 1.0) * c.dt_s, 1e-12);
    EXPECT_NEAR(d.half_wavelength_m(1.5), 0.75 * c.length_s, 1e-12);  // speed × L / 2
    EXPECT_GE(d.cutoff_3db_hz() * L, c.f3_L_lo);
    EXPECT_LE(d.cutoff_3db_hz() * L, c.f3_L_hi);
    EXPECT_GE(d.cutoff_6db_hz() * L, c.f6_L_lo);
    EXPECT_LE(d.cutoff_6db_hz() * L, c.f6_L_hi);
    EXPECT_GE(d.first_null_hz() * L, c.null_L_lo);
    EXPECT_LE(d.first_null_hz() * L, c.null_L_hi);
    EXPECT_GE(d.stopband_attenuation_db(), c.atten_lo);
    EXPECT_LE(d.stopband_attenuation_db(), c.atten_hi);
    EXPECT_NEAR(std::fabs(d.response(d.cutoff_3db_hz())), std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(std::fabs(d.response(d.cutoff_6db_hz())), 0.5, 1e-9);
    // Above the first null nothing exceeds the reported stopband level (dense check to Nyquist).
    const double level = std::pow(10.0, -d.stopband_attenuation_db() / 20.0);
    double worst = 0.0;
    for (double f = d.first_null_hz(); f <= 0.5 / c.dt_s; f += 0.05 / L)
      worst = std::max(worst, std::fabs(d.response(f)));
    EXPECT_LE(worst, level * (1.0 + 1e-6));
    std::cout << "[figures] " << (c.kind == LowPassKind::kBoxcar ? "boxcar" : "blackman") << " L=" << L
              << " s dt=" << c.dt_s << " s: taps " << d.num_taps() << ", -3 dB " << d.cutoff_3db_hz() << " Hz ("
              << d.cutoff_3db_hz() * L << "/L), -6 dB " << d.cutoff_6db_hz() << " Hz, first null " << d.first_null_hz()
              << " Hz, stopband " << d.stopband_attenuation_db() << " dB, delay " << d.delay_s() << " s\n";
  }
}

// The boxcar's response is the Dirichlet kernel sin(πfNdt)/(N sin(πf dt)); its first null is exactly 1/L.
TEST(LowPassDesign, BoxcarResponseIsTheDirichletKernel) {
  for (double dt : {1.0, 0.05}) {
    const LowPassDesign d(LowPassKind::kBoxcar, 60.0, dt);
    const double n = static_cast<double>(d.num_taps());
    for (double f : {0.001, 0.007, 0.01, 0.0123, 0.02, 0.05, 0.1, 0.3, 0.49}) {
      const double dirichlet = std::sin(kPi * f * n * dt) / (n * std::sin(kPi * f * dt));
      EXPECT_NEAR(d.response(f), dirichlet, 1e-13) << "f " << f << " dt " << dt;
    }
    EXPECT_NEAR(d.first_null_hz(), 1.0 / 60.0, 1e-9);
    const double f3 = d.cutoff_3db_hz();
    EXPECT_NEAR(std::sin(kPi * f3 * n * dt) / (n * std::sin(kPi * f3 * dt)), std::sqrt(0.5), 1e-9);
  }
}

// With f_c → 0 the sinc is flat over the window and the filter is the Blackman window itself. Its
// continuous transform is closed-form: with D(u) = sin(πu)/(πu), u = f·L,
//   W(u)/W(0) = [0.42 D(u) + 0.25 (D(u−1) + D(u+1)) + 0.04 (D(u−2) + D(u+2))] / 0.42,
// whose |W| = 1/√2 and 1/2 points (solved by bisection here) the N = 600 design must match to 0.004/L
// (discretisation). Harris (1978), Proc. IEEE 66(1), Table I, Blackman: highest sidelobe −58 dB, 3.0-dB
// and 6.0-dB bandwidths 1.68 and 2.35 bins (full widths, bin = 1/L); the closed form gives 1.644 and
// 2.299 bins, 2 % narrower than the table, so the table is checked to 3 %; first null at 3 bins.
TEST(LowPassDesign, BlackmanWindowLimitMatchesClosedFormAndHarris1978) {
  auto D = [](double u) { return u == 0.0 ? 1.0 : std::sin(kPi * u) / (kPi * u); };
  auto W = [&](double u) {
    return (0.42 * D(u) + 0.25 * (D(u - 1.0) + D(u + 1.0)) + 0.04 * (D(u - 2.0) + D(u + 2.0))) / 0.42;
  };
  auto solve = [&](double level) {  // W decreases monotonically on [0, 3]
    double lo = 0.0, hi = 3.0;
    for (int i = 0; i < 100; ++i) (W(0.5 * (lo + hi)) >= level ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
  };
  const double u3 = solve(std::sqrt(0.5)), u6 = solve(0.5);
  EXPECT_NEAR(u3, 0.8218, 1e-4);
  EXPECT_NEAR(u6, 1.1494, 1e-4);
  const LowPassDesign d(LowPassKind::kBlackman, 600.0, 1.0, 1e-9);
  const double L = d.length_s();
  EXPECT_NEAR(d.cutoff_3db_hz() * L, u3, 0.004);
  EXPECT_NEAR(d.cutoff_6db_hz() * L, u6, 0.004);
  EXPECT_NEAR(2.0 * d.cutoff_3db_hz() * L, 1.68, 0.03 * 1.68);
  EXPECT_NEAR(2.0 * d.cutoff_6db_hz() * L, 2.35, 0.03 * 2.35);
  EXPECT_NEAR(d.stopband_attenuation_db(), 58.0, 0.6);
  EXPECT_NEAR(d.first_null_hz() * L, 3.0, 0.02);  // Blackman main-lobe half-width: 3 bins
}

TEST(LowPassDesign, TapsAreSymmetricWithZeroEndsAndUnitSum) {
  for (double L : {10.0, 60.0, 61.0, 300.0, 1234.0}) {
    const LowPassDesign d(LowPassKind::kBlackman, L, 1.0);
    const auto& h = d.taps();
    double sum = 0.0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      EXPECT_EQ(h[i], h[h.size() - 1 - i]) << "L " << L << " i " << i;
      sum += h[i];
    }
    EXPECT_EQ(h.front(), 0.0);
    EXPECT_NEAR(sum, 1.0, 1e-12) << "L " << L;
    EXPECT_NEAR(d.response(0.0), 1.0, 1e-12) << "L " << L;
  }
}

TEST(LowPassDesign, RejectsBadDesigns) {
  EXPECT_THROW(LowPassDesign(LowPassKind::kBlackman, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(LowPassDesign(LowPassKind::kBlackman, -60.0, 1.0), std::invalid_argument);
  EXPECT_THROW(LowPassDesign(LowPassKind::kBlackman, 60.0, 0.0), std::invalid_argument);
  EXPECT_THROW(LowPassDesign(LowPassKind::kBlackman, 60.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(LowPassDesign(LowPassKind::kBlackman, 2.0, 1.0), std::invalid_argument);        // 2 taps
  EXPECT_THROW(LowPassDesign(LowPassKind::kBlackman, 60.0, 1.0, 0.5), std::invalid_argument);  // f_c = Nyquist
  EXPECT_THROW(LowPassDesign(LowPassKind::kBlackman, 60.0, 1.0, -0.01), std::invalid_argument);
  EXPECT_THROW(LowPassDesign(LowPassKind::kBoxcar, 60.0, 1.0, 0.01), std::invalid_argument);
  EXPECT_THROW(LowPassDesign(LowPassKind::kBoxcar, 0.2, 1.0), std::invalid_argument);  // 0 taps
  EXPECT_NO_THROW(LowPassDesign(LowPassKind::kBoxcar, 1.0, 1.0));
}

// ---------------------------------------------------------------------------------------------------------
// Streaming: gain, phase, delay

TEST(LowPassFilter, DcGainIsOne) {
  for (auto kind : {LowPassKind::kBlackman, LowPassKind::kBoxcar}) {
    for (double L : {60.0, 61.0, 300.0}) {
      LowPassFilter f(LowPassDesign(kind, L, 1.0), LowPassConfig{});
      const double g = 9.80123456789;
      const auto outs = run(f, kT0, kNsPerSecond, 700, [&](int, std::size_t) { return g; });
      ASSERT_EQ(outs.size(), 700u - f.design().num_taps() + 1u);
      for (const auto& o : outs) ASSERT_NEAR(o.v[0], g, 1e-12 * g) << "L " << L;
    }
  }
}

// A linear filter in steady state maps sin(2πft + φ) to A(f)·sin(2πf t_c + φ) at the window centre t_c
// (zero phase). Checked against the design's response to 1e-12, with A(f) itself bounded: stopband
// (f ≥ 5/L, beyond the first null ≈ 4.1/L) below the reported ≥ 76 dB; passband f = 0.1/L within 0.5 %.
TEST(LowPassFilter, SinusoidsPassOrStopAsDesigned) {
  const LowPassDesign design(LowPassKind::kBlackman, 60.0, 1.0);
  const double L = design.length_s();
  ASSERT_GE(design.stopband_attenuation_db(), 76.0);
  const double stop_level = std::pow(10.0, -76.0 / 20.0);  // 1.6e-4
  struct Case {
    double f_hz;
    bool stop;
  };
  for (const auto& c : {Case{0.1 / L, false}, Case{0.3 / L, false}, Case{5.0 / L, true}, Case{6.0 / L, true},
                        Case{0.2, true}, Case{0.3, true}, Case{0.45, true}}) {
    LowPassFilter f(design, LowPassConfig{});
    const double phi = 0.3;
    auto x = [&](double t_s) { return std::sin(2.0 * kPi * c.f_hz * t_s + phi); };
    const auto outs = run(f, kT0, kNsPerSecond, 2000, [&](int i, std::size_t) { return x(i); });
    const double a = design.response(c.f_hz);
    double peak = 0.0;
    for (const auto& o : outs) {
      ASSERT_NEAR(o.v[0], a * x(seconds(o.t_ns)), 1e-12) << "f " << c.f_hz;
      peak = std::max(peak, std::fabs(o.v[0]));
    }
    if (c.stop) {
      EXPECT_LE(std::fabs(a), stop_level) << "f " << c.f_hz;
      EXPECT_LE(peak, stop_level) << "f " << c.f_hz;
    } else {
      EXPECT_GE(a, c.f_hz * L < 0.15 ? 0.995 : 0.95) << "f " << c.f_hz;
      EXPECT_LE(a, 1.0) << "f " << c.f_hz;
      EXPECT_GE(peak, 0.99 * a) << "f " << c.f_hz;  // the output does reach the passed amplitude
    }
  }
}

// Zero-phase: on x = a + r·t the output equals x at the stamped time (symmetric taps, even and odd N).
// Causal: the same values stamped at the newest sample, so x(stamp) − y = r·delay_s().
TEST(LowPassFilter, ZeroPhaseHasNoDelayOnARampAndCausalDelayIsDelayS) {
  const double a = 3.0, r = 0.01;  // units, units/s
  auto ramp = [&](double t_s) { return a + r * t_s; };
  for (auto kind : {LowPassKind::kBlackman, LowPassKind::kBoxcar}) {
    for (double L : {60.0, 61.0, 300.0}) {
      for (double dt : {1.0, 0.05}) {
        const LowPassDesign d(kind, L, dt);
        const auto dt_ns = static_cast<std::int64_t>(std::llround(dt * 1e9));
        const int n = static_cast<int>(3.0 * L / dt) + 10;
        LowPassConfig zc;
        LowPassFilter zp(d, zc);
        const auto z = run(zp, kT0, dt_ns, n, [&](int i, std::size_t) { return ramp(i * dt); });
        ASSERT_FALSE(z.empty());
        EXPECT_EQ(zp.delay_s(), 0.0);
        for (const auto& o : z) ASSERT_NEAR(o.v[0], ramp(seconds(o.t_ns)), 1e-12 * ramp(seconds(o.t_ns))) << L;
        LowPassConfig cc;
        cc.mode = LowPassMode::kCausal;
        LowPassFilter ca(d, cc);
        const auto c = run(ca, kT0, dt_ns, n, [&](int i, std::size_t) { return ramp(i * dt); });
        ASSERT_EQ(c.size(), z.size());
        EXPECT_EQ(ca.delay_s(), d.delay_s());
        for (std::size_t i = 0; i < c.size(); ++i) {
          EXPECT_EQ(c[i].v[0], z[i].v[0]);       // same taps, same data
          EXPECT_EQ(c[i].t_ns, c[i].t_last_ns);  // stamped at the newest sample
          const double delay = (ramp(seconds(c[i].t_ns)) - c[i].v[0]) / r;
          ASSERT_NEAR(delay, ca.delay_s(), 1e-9) << "L " << L << " dt " << dt;
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------------------
// The seed's processing and the output grid

// Boxcar 60 s of a 1 Hz log, one output a minute on the UTC grid: each output is the plain mean of that
// minute's 60 samples, bit for bit, stamped at the minute's centre (+29.5 s). The partial first and last
// minutes are not output and are counted.
TEST(LowPassFilter, Boxcar60sIsThePlainMinuteMean) {
  LowPassConfig cfg;
  cfg.channels = 2;
  cfg.output_interval_s = 60.0;
  LowPassFilter f(LowPassDesign::boxcar_60s_1hz(), cfg);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::int64_t t_start = kT0 + 17 * kNsPerSecond;  // 37 s into a minute
  const int n = 3 * 3600 + 25;
  std::vector<double> x(n);
  for (auto& v : x) v = 9.81 + 1e-4 * noise(rng);
  const auto outs = run(f, t_start, kNsPerSecond, n, [&](int i, std::size_t c) { return c == 0 ? x[i] : -x[i]; });
  // Minutes wholly inside the data.
  const std::int64_t minute = 60 * kNsPerSecond;
  std::int64_t m0 = (t_start + minute - 1) / minute * minute;
  std::size_t k = 0;
  for (std::int64_t m = m0; m + 59 * kNsPerSecond <= t_start + (n - 1) * kNsPerSecond; m += minute, ++k) {
    ASSERT_LT(k, outs.size());
    const auto i0 = static_cast<int>((m - t_start) / kNsPerSecond);
    double sum = 0.0;
    for (int i = i0; i < i0 + 60; ++i) sum += x[i];
    const double mean = sum / 60.0;
    EXPECT_EQ(outs[k].v[0], mean) << "minute " << k;
    double nsum = 0.0;
    for (int i = i0; i < i0 + 60; ++i) nsum += -x[i];
    EXPECT_EQ(outs[k].v[1], nsum / 60.0);
    EXPECT_EQ(outs[k].t_first_ns, m);
    EXPECT_EQ(outs[k].t_last_ns, m + 59 * kNsPerSecond);
    EXPECT_EQ(outs[k].t_ns, m + 29'500'000'000LL);
    EXPECT_EQ(outs[k].support, 60u);
    EXPECT_EQ(outs[k].flags, 0u);
  }
  EXPECT_EQ(k, 180u);
  EXPECT_EQ(outs.size(), k);
  EXPECT_EQ(f.stats().outputs, k);
  EXPECT_EQ(f.stats().windows_dropped, 2u);  // the partial first and last minutes
}

// Decimation selects windows; it does not change them: every 60-s output of a 300-s Blackman equals the
// undecimated filter's output for the same window, and the windows start on the minute grid.
TEST(LowPassFilter, DecimationPicksWindowsOnTheGrid) {
  const LowPassDesign d(LowPassKind::kBlackman, 300.0, 1.0);
  LowPassConfig every;
  LowPassConfig dec;
  dec.output_interval_s = 60.0;
  dec.output_anchor_ns = 7 * kNsPerSecond;  // grid at hh:mm:07
  LowPassFilter fa(d, every), fd(d, dec);
  auto x = [](int i, std::size_t) { return std::sin(0.001 * i) + 0.1 * std::cos(0.37 * i); };
  const auto all = run(fa, kT0, kNsPerSecond, 4000, x);
  const auto sel = run(fd, kT0, kNsPerSecond, 4000, x);
  ASSERT_GT(sel.size(), 50u);
  EXPECT_LE(fd.ready_capacity(), 12u);
  for (std::size_t k = 0; k < sel.size(); ++k) {
    EXPECT_EQ((sel[k].t_first_ns - 7 * kNsPerSecond) % (60 * kNsPerSecond), 0) << k;
    if (k > 0) {
      EXPECT_EQ(sel[k].t_ns - sel[k - 1].t_ns, 60 * kNsPerSecond);
    }
    const auto i = static_cast<std::size_t>((sel[k].t_first_ns - kT0) / kNsPerSecond);
    ASSERT_LT(i, all.size());
    EXPECT_EQ(all[i].t_first_ns, sel[k].t_first_ns);
    EXPECT_EQ(sel[k].v[0], all[i].v[0]);
    EXPECT_EQ(sel[k].t_ns, all[i].t_ns);
  }
}

// ---------------------------------------------------------------------------------------------------------
// Gaps, time going backwards, edges

TEST(LowPassFilter, GapResetsAndNoOutputSpansIt) {
  const LowPassDesign d(LowPassKind::kBlackman, 30.0, 1.0);
  LowPassFilter f(d, LowPassConfig{});  // max gap 1.5 s
  std::vector<Out> outs;
  double v = 1.0;
  std::vector<std::int64_t> times;
  for (int i = 0; i < 200; ++i) times.push_back(kT0 + i * kNsPerSecond);          // 0 … 199 s
  for (int i = 201; i < 400; ++i) times.push_back(kT0 + i * kNsPerSecond);        // one sample missing
  for (int i = 0; i < 100; ++i) times.push_back(kT0 + (500 + i) * kNsPerSecond);  // 100-s gap
  for (auto t : times) {
    v += 0.5;
    f.push(t, &v);
    drain(f, outs);
  }
  f.flush();
  drain(f, outs);
  EXPECT_EQ(f.stats().resets_gap, 2u);
  EXPECT_EQ(outs.size(), (200u - 29u) + (199u - 29u) + (100u - 29u));
  for (const auto& o : outs) {
    const bool spans1 = o.t_first_ns <= kT0 + 199 * kNsPerSecond && o.t_last_ns >= kT0 + 201 * kNsPerSecond;
    const bool spans2 = o.t_first_ns <= kT0 + 399 * kNsPerSecond && o.t_last_ns >= kT0 + 500 * kNsPerSecond;
    EXPECT_FALSE(spans1 || spans2) << seconds(o.t_first_ns) << " … " << seconds(o.t_last_ns);
    EXPECT_EQ(o.t_last_ns - o.t_first_ns, 29 * kNsPerSecond);
  }
  // A larger max gap bridges the missing sample (counted as an off-nominal step) but not the 100-s gap.
  LowPassConfig tolerant;
  tolerant.max_gap_s = 2.5;
  LowPassFilter g(d, tolerant);
  for (auto t : times) {
    g.push(t, &v);
    LowPassOutput o;
    while (g.pop(o)) {
    }
  }
  EXPECT_EQ(g.stats().resets_gap, 1u);
  EXPECT_EQ(g.stats().steps_off_nominal, 1u);
}

TEST(LowPassFilter, TimeGoingBackwardsOrRepeatingResets) {
  const LowPassDesign d(LowPassKind::kBoxcar, 10.0, 1.0);
  LowPassFilter f(d, LowPassConfig{});
  std::vector<Out> outs;
  double v = 0.0;
  for (int i = 0; i < 20; ++i) {
    v = i;
    f.push(kT0 + i * kNsPerSecond, &v);
    drain(f, outs);
  }
  EXPECT_EQ(outs.size(), 11u);
  v = 100.0;
  f.push(kT0 + 5 * kNsPerSecond, &v);  // backwards: a new segment starts here
  drain(f, outs);
  EXPECT_EQ(f.stats().resets_backwards, 1u);
  EXPECT_EQ(f.window_support(), 1u);
  f.push(kT0 + 5 * kNsPerSecond, &v);  // duplicate time
  EXPECT_EQ(f.stats().resets_backwards, 2u);
  for (int i = 6; i < 20; ++i) {
    f.push(kT0 + i * kNsPerSecond, &v);
    drain(f, outs);
  }
  // Second segment 5 … 19 s: 15 samples → 6 windows, all of the constant 100.
  ASSERT_EQ(outs.size(), 11u + 6u);
  for (std::size_t k = 11; k < outs.size(); ++k) {
    EXPECT_EQ(outs[k].v[0], 100.0);
    EXPECT_GE(outs[k].t_first_ns, kT0 + 5 * kNsPerSecond);
  }
}

// emit_edges: windows truncated by the data edges come out renormalised and flagged, while their tap
// weight is ≥ 0.5, so the stamps run on without a hole from half a window before … after the data.
// For N = 60: 30 leading and 30 trailing edge outputs, 29 + 29 windows too thin (counted).
TEST(LowPassFilter, EdgeOutputsAreRenormalisedAndFlagged) {
  const LowPassDesign d(LowPassKind::kBlackman, 60.0, 1.0);
  LowPassConfig cfg;
  cfg.emit_edges = true;
  LowPassFilter f(d, cfg);
  const int n = 500;
  const auto outs = run(f, kT0, kNsPerSecond, n, [](int, std::size_t) { return 5.0; });
  EXPECT_EQ(f.stats().outputs, static_cast<std::uint64_t>(n - 59));
  EXPECT_EQ(f.stats().edge_outputs, 60u);
  EXPECT_EQ(f.stats().windows_dropped, 58u);
  ASSERT_EQ(outs.size(), static_cast<std::size_t>(n - 59 + 60));
  EXPECT_EQ(outs.front().t_ns, kT0 - kNsPerSecond / 2);                          // centre half a sample before
  EXPECT_EQ(outs.back().t_ns, kT0 + (n - 1) * kNsPerSecond + kNsPerSecond / 2);  // … and after the data
  for (std::size_t k = 0; k < outs.size(); ++k) {
    const auto& o = outs[k];
    if (k > 0) {
      ASSERT_EQ(o.t_ns - outs[k - 1].t_ns, kNsPerSecond);
    }
    const bool edge = (o.flags & kFlagFilterEdge) != 0;
    EXPECT_EQ(edge, o.support < 60u);
    EXPECT_EQ(edge, k < 30 || k >= outs.size() - 30);
    EXPECT_GE(o.weight, 0.5 - 1e-12);
    EXPECT_NEAR(o.v[0], 5.0, 5e-12);
    EXPECT_GE(o.t_first_ns, kT0);
    EXPECT_LE(o.t_last_ns, kT0 + (n - 1) * kNsPerSecond);
  }
  // Causal: leading edges as soon as half a window is in; no trailing edges (they would be stamped after
  // the data); the 59 trailing windows are counted as dropped.
  LowPassConfig cc = cfg;
  cc.mode = LowPassMode::kCausal;
  LowPassFilter c(d, cc);
  const auto co = run(c, kT0, kNsPerSecond, n, [](int, std::size_t) { return 5.0; });
  EXPECT_EQ(c.stats().edge_outputs, 30u);
  EXPECT_EQ(c.stats().windows_dropped, 29u + 59u);
  ASSERT_EQ(co.size(), static_cast<std::size_t>(n - 59 + 30));
  EXPECT_EQ(co.front().t_ns, kT0 + 29 * kNsPerSecond);  // 30 samples in
  for (const auto& o : co) EXPECT_EQ(o.t_ns, o.t_last_ns);
}

// ---------------------------------------------------------------------------------------------------------
// Channels and flags

// A NaN in one channel leaves the other channels bit-identical, is excluded from its own channel with the
// taps renormalised, and flags every output whose window holds it.
TEST(LowPassFilter, NonFiniteValueIsExcludedFromItsChannelOnly) {
  const LowPassDesign d(LowPassKind::kBlackman, 40.0, 1.0);
  LowPassConfig cfg;
  cfg.channels = 3;
  LowPassFilter f(d, cfg), ref(d, cfg);
  const int bad = 100;
  auto x = [&](int i, std::size_t c) { return c == 0 ? std::sin(0.05 * i) : (c == 1 ? 2.5 : -1.0 * i); };
  auto x_nan = [&](int i, std::size_t c) { return (c == 1 && i == bad) ? std::nan("") : x(i, c); };
  const auto o = run(f, kT0, kNsPerSecond, 300, x_nan);
  const auto r = run(ref, kT0, kNsPerSecond, 300, x);
  ASSERT_EQ(o.size(), r.size());
  EXPECT_EQ(f.stats().nonfinite_values, 1u);
  const std::int64_t t_bad = kT0 + bad * kNsPerSecond;
  std::size_t flagged = 0;
  for (std::size_t k = 0; k < o.size(); ++k) {
    const bool holds = o[k].t_first_ns <= t_bad && t_bad <= o[k].t_last_ns;
    EXPECT_EQ((o[k].flags & kFlagRejectedInput) != 0, holds) << k;
    EXPECT_EQ(o[k].v[0], r[k].v[0]);
    EXPECT_EQ(o[k].v[2], r[k].v[2]);
    EXPECT_EQ(o[k].sup[0], 40u);
    EXPECT_EQ(o[k].sup[1], holds ? 39u : 40u);
    EXPECT_NEAR(o[k].v[1], 2.5, 1e-12);  // renormalised over the finite samples
    flagged += holds ? 1 : 0;
  }
  EXPECT_EQ(flagged, 40u);
}

TEST(LowPassFilter, InputFlagsAreOredOverTheWindow) {
  const LowPassDesign d(LowPassKind::kBoxcar, 20.0, 1.0);
  LowPassFilter f(d, LowPassConfig{});
  std::vector<Out> outs;
  const int clip = 50;
  for (int i = 0; i < 120; ++i) {
    const double v = 1.0;
    f.push(kT0 + i * kNsPerSecond, &v, i == clip ? kFlagClipped : (i == 90 ? kFlagTurn : 0u));
    if (i == clip + 5) {
      EXPECT_EQ(f.window_flags(), kFlagClipped);
    }
    if (i == clip + 25) {
      EXPECT_EQ(f.window_flags(), 0u);
    }
    drain(f, outs);
  }
  std::size_t clipped = 0;
  for (const auto& o : outs) {
    const std::int64_t tc = kT0 + clip * kNsPerSecond, tt = kT0 + 90 * kNsPerSecond;
    EXPECT_EQ((o.flags & kFlagClipped) != 0, o.t_first_ns <= tc && tc <= o.t_last_ns);
    EXPECT_EQ((o.flags & kFlagTurn) != 0, o.t_first_ns <= tt && tt <= o.t_last_ns);
    EXPECT_EQ(o.flags & kFlagFilterEdge, 0u);
    clipped += (o.flags & kFlagClipped) ? 1 : 0;
  }
  EXPECT_EQ(clipped, 20u);
}

// ---------------------------------------------------------------------------------------------------------
// Memory

// After construction, pushing, popping and flushing allocate nothing (4 channels, 20 Hz, Blackman 300 s,
// edges, decimation, a gap in the middle: every code path of push/flush/pop).
TEST(LowPassFilter, NoAllocationPerSample) {
  LowPassConfig cfg;
  cfg.channels = 4;
  cfg.output_interval_s = 60.0;
  cfg.emit_edges = true;
  LowPassFilter f(LowPassDesign(LowPassKind::kBlackman, 300.0, 0.05), cfg);
  double v[4] = {0, 0, 0, 0};
  LowPassOutput o;
  std::size_t outputs = 0;
  double checksum = 0.0;
  const std::size_t before = g_allocations.load();
  for (int i = 0; i < 60000; ++i) {
    const std::int64_t t = kT0 + i * 50'000'000LL + (i >= 30000 ? 600 * kNsPerSecond : 0);
    for (int c = 0; c < 4; ++c) v[c] = std::sin(0.001 * i + c);
    if (i == 12345) v[2] = std::nan("");
    f.push(t, v, i == 777 ? kFlagClipped : 0u);
    while (f.pop(o)) {
      ++outputs;
      checksum += o.value(0);
    }
  }
  f.flush();
  while (f.pop(o)) ++outputs;
  const std::size_t after = g_allocations.load();
  EXPECT_EQ(after - before, 0u);
  EXPECT_GT(outputs, 40u);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_EQ(f.stats().resets_gap, 1u);
}

// The ready ring holds everything one call can produce (here a gap ending a segment with 30 trailing edge
// outputs); not draining it is a usage error, reported, not an overwrite.
TEST(LowPassFilter, ReadyRingCapacityAndUndrainedPush) {
  LowPassConfig cfg;
  cfg.emit_edges = true;
  LowPassFilter f(LowPassDesign(LowPassKind::kBlackman, 60.0, 1.0), cfg);
  EXPECT_EQ(f.ready_capacity(), 60u);
  std::vector<Out> outs;
  double v = 1.0;
  for (int i = 0; i < 100; ++i) {
    f.push(kT0 + i * kNsPerSecond, &v);
    drain(f, outs);
  }
  const std::size_t ready = f.push(kT0 + 1000 * kNsPerSecond, &v);  // gap: flushes the trailing edges
  EXPECT_EQ(ready, 30u);
  EXPECT_LE(ready, f.ready_capacity());
  EXPECT_THROW(f.push(kT0 + 1001 * kNsPerSecond, &v), std::logic_error);
  EXPECT_THROW(f.flush(), std::logic_error);
  drain(f, outs);
  EXPECT_EQ(f.ready(), 0u);
  EXPECT_NO_THROW(f.push(kT0 + 1001 * kNsPerSecond, &v));
  f.reset();
  EXPECT_EQ(f.window_support(), 0u);
}

TEST(LowPassFilter, RejectsBadConfiguration) {
  const LowPassDesign d(LowPassKind::kBlackman, 60.0, 1.0);
  auto with = [&](auto mutate) {
    LowPassConfig c;
    mutate(c);
    return c;
  };
  EXPECT_THROW(LowPassFilter(d, with([](LowPassConfig& c) { c.channels = 0; })), std::invalid_argument);
  EXPECT_THROW(LowPassFilter(d, with([](LowPassConfig& c) { c.output_interval_s = -1.0; })), std::invalid_argument);
  EXPECT_THROW(LowPassFilter(d, with([](LowPassConfig& c) { c.max_gap_s = 0.5; })), std::invalid_argument);
  EXPECT_THROW(LowPassFilter(d, with([](LowPassConfig& c) { c.max_gap_s = -2.0; })), std::invalid_argument);
  EXPECT_THROW(LowPassFilter(d, with([](LowPassConfig& c) { c.min_weight = 0.0; })), std::invalid_argument);
  EXPECT_THROW(LowPassFilter(d, with([](LowPassConfig& c) { c.min_weight = 1.5; })), std::invalid_argument);
  EXPECT_NO_THROW(LowPassFilter(d, with([](LowPassConfig& c) { c.max_gap_s = 1.0; })));
}

// The sweep of complete windows (kLowPassPipelineChannels: the pipeline's output filter, with AVX2 where the CPU has
// it; 22, 20, 15, 8, 4, 1 and 7 channels on the other paths) gives, bit for bit, each channel's plain
// in-order sum Σ h_k·x_k over the window. ctest runs this once more with AUVGRAV_NO_AVX2=1
// (engine_lowpass_test_no_avx2), so both paths of the pipeline channels are checked.
TEST(LowPassFilter, SweepOfCompleteWindowsEqualsEachChannelsOwnSum) {
  std::printf("pipeline-channel sweep with AVX2: %s\n", lowpass_uses_avx2() ? "yes" : "no");
  const std::size_t counts[] = {kLowPassPipelineChannels, 22, 20, 15, 8, 4, 1, 7};
  for (std::size_t channels : counts) {
    const LowPassDesign d(LowPassKind::kBlackman, 30.0, 0.05);  // 600 taps at 20 Hz
    LowPassConfig cfg;
    cfg.channels = channels;
    cfg.output_interval_s = 2.0;
    LowPassFilter f(d, cfg);
    std::mt19937_64 rng(channels);
    std::normal_distribution<double> n01;
    const int n = 4000;
    std::vector<std::vector<double>> x(n, std::vector<double>(channels));
    for (auto& row : x)
      for (auto& v : row) v = 9.8 + 1e-3 * n01(rng);
    const auto outs = run(f, kT0, 50'000'000, n, [&](int i, std::size_t c) { return x[static_cast<std::size_t>(i)][c]; });
    const auto& h = d.taps();
    int complete = 0;
    for (const auto& o : outs) {
      if (o.flags & kFlagFilterEdge) continue;
      ++complete;
      const auto first = static_cast<std::size_t>((o.t_first_ns - kT0) / 50'000'000);
      ASSERT_EQ(o.support, h.size());
      for (std::size_t c = 0; c < channels; ++c) {
        double sum = 0.0;
        for (std::size_t k = 0; k < h.size(); ++k) sum += h[k] * x[first + k][c];
        ASSERT_EQ(std::memcmp(&sum, &o.v[c], sizeof sum), 0) << channels << " channels, channel " << c << ": " << sum << " vs " << o.v[c];
      }
    }
    EXPECT_GT(complete, 50) << channels;
  }
}

// The pipeline's rows (kLowPassPipelineChannels) take their finiteness from the row's sum (lowpass.cpp,
// push). With NaN, +inf and −inf in some channels, and rows of finite values whose sum overflows to inf,
// every channel must come out as a one-channel filter fed that channel alone gives it (the generic path):
// the same bits, support and flags.
TEST(LowPassFilter, PipelineRowsWithNonFiniteValuesEqualOneChannelFilters) {
  constexpr std::size_t C = kLowPassPipelineChannels;
  const LowPassDesign d(LowPassKind::kBlackman, 30.0, 0.05);
  LowPassConfig cfg;
  cfg.channels = C;
  cfg.output_interval_s = 2.0;
  cfg.emit_edges = true;
  const int n = 6000;
  std::mt19937_64 rng(24);
  std::normal_distribution<double> n01;
  std::vector<std::vector<double>> x(n, std::vector<double>(C));
  for (int i = 0; i < n; ++i)
    for (std::size_t c = 0; c < C; ++c) x[static_cast<std::size_t>(i)][c] = 9.8 + 1e-3 * n01(rng);
  const double inf = std::numeric_limits<double>::infinity();
  for (int i : {100, 1500, 1501, 3333}) x[static_cast<std::size_t>(i)][3] = std::nan("");
  x[2000][7] = inf;
  x[2600][C - 1] = -inf;
  x[2600][0] = std::nan("");
  for (int i : {4000, 4001}) {  // all finite, but the row's sum is inf
    x[static_cast<std::size_t>(i)][5] = 1.7e308;
    x[static_cast<std::size_t>(i)][6] = 1.7e308;
  }
  LowPassFilter all(d, cfg);
  const auto outs = run(all, kT0, 50'000'000, n, [&](int i, std::size_t c) { return x[static_cast<std::size_t>(i)][c]; });
  ASSERT_GT(outs.size(), 100u);
  int rejected = 0;
  for (const auto& o : outs) rejected += (o.flags & kFlagRejectedInput) ? 1 : 0;
  EXPECT_GT(rejected, 10);
  for (std::size_t c = 0; c < C; ++c) {
    LowPassConfig one = cfg;
    one.channels = 1;
    LowPassFilter f(d, one);
    const auto o1 = run(f, kT0, 50'000'000, n, [&](int i, std::size_t) { return x[static_cast<std::size_t>(i)][c]; });
    ASSERT_EQ(o1.size(), outs.size()) << c;
    for (std::size_t k = 0; k < outs.size(); ++k) {
      ASSERT_EQ(outs[k].t_ns, o1[k].t_ns) << c << " " << k;
      ASSERT_EQ(outs[k].sup[c], o1[k].sup[0]) << "channel " << c << " output " << k;
      const bool both_nan = std::isnan(outs[k].v[c]) && std::isnan(o1[k].v[0]);
      ASSERT_TRUE(both_nan || std::memcmp(&outs[k].v[c], &o1[k].v[0], sizeof(double)) == 0)
          << "channel " << c << " output " << k << ": " << outs[k].v[c] << " vs " << o1[k].v[0];
    }
  }
  EXPECT_EQ(all.stats().nonfinite_values, 7u);
}

#!/usr/bin/env python3
"""Side-by-side CPU throughput of auvgrav and the Python peers (DGP, shipgrav) on one input (issue 16).

The input is the peers' own kind: a 1 Hz AUV survey (scenarios/survey_lawnmower.yaml with 1 Hz triax and
navigation and as many survey lines as the sample count needs), simulated once per size by
`auvgrav simulate`. The systems then run interleaved in one loop, each in its own child process, and
the script prints each one's user + sys CPU time (os.wait4), samples per CPU second, peak RSS, and the
ratios to auvgrav. Wall time is printed too but is not the figure to compare on a shared machine.

  auvgrav-csv     auvgrav process --triax triax.csv --nav nav.csv --ties ties.csv
  auvgrav-binary  the same from AUVGRAV1 binary (auvgrav convert, not timed)
  shipgrav        its array functions on the same CSVs (pandas read, eotvos_full, longman_tide_prediction,
                  wgs_grav, a 0.2224 mGal/m free-water term, scipy firwin Blackman low-pass + filtfilt,
                  CSV out), when `import shipgrav` works
  dgp             DGP's dgp.lib.transform.gravity (eotvos_correction, latitude_correction,
                  free_air_correction) and the same low-pass, when `import dgp` works

A peer that is not installed is skipped with a message saying so (nothing is installed from the network);
one that fails (e.g. DGP's np.float under NumPy ≥ 1.24) is reported FAILED with its error, not timed.
The peers' runs are the processing chain a user of each would write; their outputs are written but their
accuracy is not compared here (tests/scenarios and the README's "Results" do that for auvgrav).

Usage: tools/compare-peers.py [--samples 1000000 [10000000 ...]] [--repeats 1] [--dir out-peers]
                              [--auvgrav build/io/auvgrav] [--keep]
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


# ------------------------------------------------------------------------------------------- peer runs
# Run in a child process: `compare-peers.py --peer-run NAME DATA_DIR OUT_CSV`.

def _load(data):
    import pandas as pd
    tr = pd.read_csv(os.path.join(data, "triax.csv"))
    nv = pd.read_csv(os.path.join(data, "nav.csv"))
    n = min(len(tr), len(nv))  # 1 Hz both, same stamps (the simulator logs them together)
    tr, nv = tr.iloc[:n], nv.iloc[:n]
    times = pd.to_datetime(tr["time"], utc=True)
    return tr, nv, times


def _lowpass(x, taps=301):
    from scipy.signal import filtfilt, firwin
    h = firwin(taps, 2.0 / taps, window="blackman", fs=2.0)  # cutoff 1/L at 1 Hz (DGP's lp_filter kind)
    return filtfilt(h, [1.0], x)


def peer_shipgrav(data, out):
    import numpy as np
    import shipgrav.grav as sgg
    tr, nv, times = _load(data)
    lat, lon, depth = nv["lat_deg"].to_numpy(), nv["lon_deg"].to_numpy(), nv["depth_m"].to_numpy()
    g = tr["v_mps2"].to_numpy() * 1e5
    eot = sgg.eotvos_full(lon, lat, -depth, 1.0)
    tide = sgg.longman_tide_prediction(lon, lat, list(times.dt.to_pydatetime()), alt=-depth)
    gamma = sgg.wgs_grav(lat)
    fw = 0.2224 * depth  # free-water gradient, mGal/m (shipgrav's submerged option)
    faa = _lowpass(g + eot + tide + fw - gamma)
    import pandas as pd
    pd.DataFrame({"time": tr["time"], "lat_deg": lat, "lon_deg": lon, "faa_mgal": faa}).to_csv(out, index=False)
    return int(np.size(faa))


def peer_dgp(data, out):
    import numpy as np
    import pandas as pd
    from dgp.lib.transform import gravity as dg  # eotvos_correction, latitude_correction, free_air_correction
    tr, nv, times = _load(data)
    frame = pd.DataFrame({"lat": nv["lat_deg"].to_numpy(), "long": nv["lon_deg"].to_numpy(),
                          "ell_ht": -nv["depth_m"].to_numpy()}, index=times)
    g = tr["v_mps2"].to_numpy() * 1e5
    eot = dg.eotvos_correction(frame).to_numpy()
    lat_corr = dg.latitude_correction(frame).to_numpy()  # −γ, mGal (added)
    fac = dg.free_air_correction(frame).to_numpy()
    # DGP's low-pass is firwin(window='blackman') + filtfilt, as _lowpass (its lp_filter's arguments
    # differ between versions).
    faa = _lowpass(g + eot + lat_corr + fac)
    pd.DataFrame({"faa_mgal": faa}, index=times).to_csv(out)
    return len(frame)


PEERS = {"shipgrav": ("shipgrav", peer_shipgrav), "dgp": ("dgp", peer_dgp)}


# ------------------------------------------------------------------------------------------- driver

def run_child(cmd, cwd=None):
    """Runs cmd; returns (exit code, user+sys CPU s, peak RSS MB, wall s, stderr tail)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = p.stderr.read()
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    wall = time.monotonic() - t0
    return p.returncode, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0, wall, err.decode(errors="replace")[-400:]


def simulate(auvgrav, samples, d):
    # ≈ 3 700 samples per 5-km line at 1.5 m/s and 1 Hz, ≈ 12 000 for the ties, descent and return.
    lines = max(1, round((samples - 12000) / 3700))
    if os.path.exists(os.path.join(d, "triax.bin")):
        return
    os.makedirs(d, exist_ok=True)
    cmd = [auvgrav, "simulate", os.path.join(ROOT, "scenarios", "survey_lawnmower.yaml"), "--out", d,
           "--set", "sensor.log_rate_hz=1", "--set", "sensor.internal_rate_hz=4", "--set", "navigation.rate_hz=1",
           "--set", f"plan.2.lawnmower.lines={lines}"]
    print(f"simulating {samples} samples at 1 Hz ({lines} lines) into {d} ...", flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    for kind in ("triax", "nav"):
        subprocess.run([auvgrav, "convert", f"--{kind}", os.path.join(d, f"{kind}.csv"), "--out",
                        os.path.join(d, f"{kind}.bin")], check=True, stdout=subprocess.DEVNULL)


def count_rows(path):
    with open(path, "rb") as f:
        return sum(1 for _ in f) - 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, nargs="+", default=[1_000_000])
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--dir", default=os.path.join(ROOT, "out-peers"))
    ap.add_argument("--auvgrav", default=os.path.join(ROOT, "build", "io", "auvgrav"))
    ap.add_argument("--keep", action="store_true", help="keep the simulated inputs and the outputs")
    ap.add_argument("--peer-run", nargs=3, metavar=("NAME", "DATA", "OUT"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.peer_run:
        name, data, out = a.peer_run
        PEERS[name][1](data, out)
        return 0
    if not os.access(a.auvgrav, os.X_OK):
        sys.exit(f"compare-peers: no auvgrav binary at {a.auvgrav} (build first, or --auvgrav PATH)")

    systems = ["auvgrav-csv", "auvgrav-binary"]
    for name, (module, _) in PEERS.items():
        probe = subprocess.run([sys.executable, "-c", f"import {module}"], capture_output=True, text=True)
        if probe.returncode == 0:
            systems.append(name)
        else:
            last = probe.stderr.strip().splitlines()[-1] if probe.stderr.strip() else "import failed"
            print(f"SKIPPED {name}: `import {module}` fails with {sys.executable} ({last}); "
                  f"install it in this Python to include it", flush=True)

    results = {}
    for samples in a.samples:
        d = os.path.join(a.dir, f"in-{samples}")
        simulate(a.auvgrav, samples, d)
        n = count_rows(os.path.join(d, "triax.csv"))
        for rep in range(a.repeats):
            for s in systems:  # interleaved: every system once per round
                out = os.path.join(a.dir, f"out-{samples}-{s}")
                shutil.rmtree(out, ignore_errors=True)
                if s.startswith("auvgrav"):
                    ext = "csv" if s == "auvgrav-csv" else "bin"
                    cmd = [a.auvgrav, "process", "--triax", os.path.join(d, f"triax.{ext}"), "--nav",
                           os.path.join(d, f"nav.{ext}"), "--ties", os.path.join(d, "ties.csv"), "--out", out]
                else:
                    os.makedirs(out, exist_ok=True)
                    cmd = [sys.executable, os.path.abspath(__file__), "--peer-run", s, d, os.path.join(out, "faa.csv")]
                rc, cpu, rss, wall, err = run_child(cmd)
                if rc != 0:
                    print(f"FAILED {s} on {n} samples (exit {rc}): {err.strip()}", flush=True)
                    continue
                best = results.get((samples, s))
                if best is None or cpu < best[0]:
                    results[(samples, s)] = (cpu, rss, wall, n)
                print(f"  {s:15s} {n:>10d} samples  CPU {cpu:8.2f} s  wall {wall:8.2f} s  peak {rss:8.1f} MB",
                      flush=True)

    print("\n| system | samples | CPU (user+sys), best | samples / CPU s | peak RSS | CPU vs auvgrav-binary |")
    print("|---|---|---|---|---|---|")
    for samples in a.samples:
        ref = results.get((samples, "auvgrav-binary"))
        for s in systems:
            r = results.get((samples, s))
            if r is None:
                continue
            cpu, rss, wall, n = r
            ratio = f"{cpu / ref[0]:.2f}×" if ref else "-"
            print(f"| {s} | {n} | {cpu:.2f} s | {n / cpu:.3g} | {rss:.0f} MB | {ratio} |")
    skipped = [p for p in PEERS if p not in systems]
    if skipped:
        print(f"\n(not run: {', '.join(skipped)} — not installed in {sys.executable})")
    if not a.keep:
        shutil.rmtree(a.dir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

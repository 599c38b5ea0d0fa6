#!/usr/bin/python3
"""The field's own tools on `auvgrav process` outputs (issue 14): every record and value comes back.

Usage: field_tools_test.py AUVGRAV_BIN SOURCE_DIR WORK_DIR TOOL [TRACK_DIR]
  TOOL = gmt     GMT's mgd77list / mgd77info / mgd77convert on anomaly.m77t
         gdal    ogr2ogr (no options) to Shapefile and GeoPackage from anomaly.geojson / anomaly_track.geojson
         netcdf  ncdump and xarray / netCDF4 (Debian's python3) on anomaly.nc
Each compares against anomaly.csv of the same run, with tolerances in units (the rounding of the format).
With TRACK_DIR, the files of that folder instead (e.g. `auvgrav replay`'s; AUVGRAV_BIN is then unused).
A missing tool is a failure (tools/install-deps.sh installs them), never a skip.
Runs with /usr/bin/python3 (Debian's modules; a pyenv python3 on PATH would not have them).
"""
import csv
import math
import os
import shutil
import subprocess
import sys

BIN, SRC, WORK, TOOL = sys.argv[1:5]
TRACK = sys.argv[5] if len(sys.argv) > 5 else None
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        print("command failed:", " ".join(args), "\n", r.stdout[-2000:], r.stderr[-2000:])
        sys.exit(1)
    return r


def mission():
    """Simulate the short CLI mission and process it (once per WORK dir)."""
    out = os.path.join(WORK, "track")
    if os.path.exists(os.path.join(out, "summary.json")):
        return out
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    sim = os.path.join(WORK, "sim")
    run([BIN, "simulate", os.path.join(SRC, "tests/data/scenarios/short_survey.yaml"), "--out", sim])
    cfg = os.path.join(WORK, "cfg.yaml")
    with open(cfg, "w") as f:
        f.write("mount_pitch_deg: 0.3\nmount_roll_deg: -0.2\nmount_yaw_deg: 0.5\nlever_arm_m: [0.0, 0.5, -0.2]\n"
                "calibration: {fit: ties, drift_rate: false, thermal: false}\n"
                "filter: {length_s: 300, output_interval_s: 10}\n")
    run([BIN, "process", "--triax", os.path.join(sim, "triax.csv"), "--nav", os.path.join(sim, "nav.csv"),
         "--ties", os.path.join(sim, "ties.csv"), "--config", cfg, "--out", out])
    return out


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def num(s):
    return float(s) if s not in ("", "nan", "NaN") else math.nan


def near(a, b, tol):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= tol


def unix_s(iso):
    # 2026-03-01T00:05:00.000000000Z -> seconds (exact to the ns through integer parts)
    import datetime
    day, frac = iso.rstrip("Z").split(".")
    dt = datetime.datetime.strptime(day, "%Y-%m-%dT%H:%M:%S").replace(tzinfo=datetime.timezone.utc)
    return int(dt.timestamp()) + int(frac) * 1e-9


out = TRACK if TRACK else mission()
rows = read_csv(os.path.join(out, "anomaly.csv"))
check(len(rows) > 50, f"anomaly.csv has {len(rows)} rows")

if TOOL == "gmt":
    m77t = os.path.join(out, "anomaly.m77t")
    work = os.path.join(WORK, "gmt")
    os.makedirs(work, exist_ok=True)
    shutil.copy(m77t, os.path.join(work, "anomaly.m77t"))
    # mgd77info -E: the record count and the time/space extent; -Mf the formatted header record.
    info = run(["gmt", "mgd77info", "anomaly.m77t", "-E"], cwd=work).stdout.strip().splitlines()
    print("\n".join(info))
    names = [x.strip() for x in info[0].lstrip("#").split("\t") if x.strip()]
    fields = [x.strip() for x in info[-1].split("\t") if x.strip()]
    n_rec = int(fields[names.index("nRec")])
    check(n_rec == len(rows), f"mgd77info -E: {n_rec} records, the CSV has {len(rows)}")
    check(int(fields[names.index("faa")]) == len(rows), "mgd77info -E: a faa value in every record")
    check(int(fields[names.index("depth")]) == len(rows), "mgd77info -E: a depth value in every record")
    hdr = {}
    for l in run(["gmt", "mgd77info", "anomaly.m77t", "-Mf"], cwd=work).stdout.splitlines():
        k, _, v = l.partition(" : ")
        hdr[k.split()[-1]] = v.strip()
    d0, d1 = rows[0]["time"][:10].split("-"), rows[-1]["time"][:10].split("-")
    for k, want in (("Survey_Identifier", "AUVGRAV"), ("Format_Acronym", "MGD77T"), ("Platform_Type_Code", "2"),
                    ("Survey_Departure_Year", d0[0]), ("Survey_Departure_Month", d0[1]),
                    ("Survey_Departure_Day", d0[2]), ("Survey_Arrival_Year", d1[0]),
                    ("Survey_Arrival_Month", d1[1]), ("Survey_Arrival_Day", d1[2]),
                    ("File_Creation_Year", d1[0]), ("File_Creation_Month", d1[1]), ("File_Creation_Day", d1[2]),
                    ("Gravity_Theoretical_Formula_Code", "8"), ("Gravity_Theoretical_Formula", "WGS84 Somigliana")):
        check(hdr.get(k) == want, f"mgd77info -Mf: {k} = {hdr.get(k)!r}, expected {want!r}")
    lat = [num(r["lat_deg"]) for r in rows]
    lon = [num(r["lon_deg"]) for r in rows]
    check(int(hdr["Topmost_Latitude"]) == math.ceil(max(lat)), "Topmost_Latitude")
    check(int(hdr["Bottommost_Latitude"]) == math.floor(min(lat)), "Bottommost_Latitude")
    check(int(hdr["Leftmost_Longitude"]) == math.floor(min(lon)), "Leftmost_Longitude")
    check(int(hdr["Rightmost_Longitude"]) == math.ceil(max(lon)), "Rightmost_Longitude")
    # Every record and value back: atime (Unix seconds), lat, lon, depth, gobs, eot, faa.
    lst = run(["gmt", "mgd77list", "anomaly.m77t", "-Fatime,lat,lon,depth,gobs,eot,faa", "--FORMAT_FLOAT_OUT=%.12g",
               "--FORMAT_CLOCK_OUT=hh:mm:ss.xxx"], cwd=work).stdout
    got = [l.split("\t") for l in lst.strip().splitlines() if l and not l.startswith("#")]
    check(len(got) == len(rows), f"mgd77list gives {len(got)} records, the CSV has {len(rows)}")
    worst = {}
    for g, r in zip(got, rows):
        t = unix_s(g[0] + "000000Z")
        lat, lon, dep, gobs, eot, faa = (num(x) for x in g[1:7])
        gamma = num(r["gamma_surface_mgal"])
        exp = {
            "time_s": (t, unix_s(r["time"]), 0.0031),  # TIME has 1e-4 min = 6 ms resolution
            "lat_deg": (lat, num(r["lat_deg"]), 5.1e-7),
            "lon_deg": (lon, num(r["lon_deg"]), 5.1e-7),
            "depth_m": (dep, num(r["depth_m"]), 5.1e-4),
            "gobs_mgal": (gobs, num(r["anomaly_mgal"]) + gamma, 1.1e-3),
            "eot_mgal": (eot, num(r["eotvos_mgal"]), 5.1e-4),
            "faa_mgal": (faa, num(r["anomaly_mgal"]), 5.1e-4),
        }
        for k, (a, b, tol) in exp.items():
            if not near(a, b, tol):
                worst.setdefault(k, (a, b, r["time"]))
    for k, v in worst.items():
        check(False, f"mgd77list {k}: {v[0]} vs the CSV's {v[1]} at {v[2]}")
    # GMT rewrites the file in its own MGD77T (-Fm -Tm) and as MGD77+ netCDF (-Tc): the same records.
    run(["gmt", "mgd77convert", "anomaly.m77t", "-Fm", "-Tc", "-V0"], cwd=work)
    ncl = run(["gmt", "mgd77list", "anomaly.nc", "-Flat,lon,faa", "--FORMAT_FLOAT_OUT=%.10g"], cwd=work).stdout
    got_nc = [l for l in ncl.strip().splitlines() if l and not l.startswith("#")]
    check(len(got_nc) == len(rows), f"GMT's MGD77+ conversion has {len(got_nc)} records, the CSV {len(rows)}")

elif TOOL == "gdal":
    work = os.path.join(WORK, "gdal")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    pts, line = os.path.join(out, "anomaly.geojson"), os.path.join(out, "anomaly_track.geojson")
    for src, name in ((pts, "points"), (line, "track")):
        for ext in ("shp", "gpkg"):
            dst = os.path.join(work, f"{name}.{ext}")
            r = subprocess.run(["ogr2ogr", dst, src], capture_output=True, text=True)
            check(r.returncode == 0, f"ogr2ogr {src} -> {dst}: {r.stderr.strip()}")
            check("ERROR" not in r.stderr, f"ogr2ogr {dst} printed an error: {r.stderr.strip()}")
            info = run(["ogrinfo", "-so", "-al", dst]).stdout
            want = len(rows) if name == "points" else 1
            check(f"Feature Count: {want}" in info, f"{dst}: feature count is not {want}:\n{info}")
            geom = "Point" if name == "points" else "Line String"
            check(f"Geometry: {geom}" in info, f"{dst}: geometry is not {geom}")
    # Every value back from the Shapefile (names cut to 10 characters by the driver) and the GeoPackage.
    for ext, names in (("shp", {"time_iso": "time_iso", "anomaly_mgal": "anomaly_mg", "sigma_mgal": "sigma_mgal",
                                 "depth_m": "depth_m", "flags": "flags", "gamma_surface_mgal": "gamma_surf"}),
                       ("gpkg", {"time_iso": "time_iso", "anomaly_mgal": "anomaly_mgal", "sigma_mgal": "sigma_mgal",
                                 "depth_m": "depth_m", "flags": "flags", "gamma_surface_mgal": "gamma_surface_mgal"})):
        dump = os.path.join(work, f"points_{ext}.csv")
        run(["ogr2ogr", "-f", "CSV", dump, os.path.join(work, f"points.{ext}"), "-lco", "GEOMETRY=AS_XY"])
        back = read_csv(dump)
        check(len(back) == len(rows), f"{ext}: {len(back)} features back, the CSV has {len(rows)}")
        bad = 0
        for b, r in zip(back, rows):
            basic = r["time"].replace("-", "").replace(":", "")
            if b[names["time_iso"]] != basic:
                bad += 1
                if bad < 3:
                    print(f"{ext}: time_iso {b[names['time_iso']]} != {basic}")
            for ours, theirs in names.items():
                if ours == "time_iso":
                    continue
                a, e = num(b[theirs]), num(r[ours])
                if not near(a, e, 1e-9 * max(1.0, abs(e))):
                    bad += 1
                    if bad < 3:
                        print(f"{ext}: {theirs} {a} != {e}")
            if not (near(num(b["X"]), num(r["lon_deg"]), 1e-12) and near(num(b["Y"]), num(r["lat_deg"]), 1e-12)):
                bad += 1
        check(bad == 0, f"{ext}: {bad} values differ from the CSV")

elif TOOL == "netcdf":
    nc = os.path.join(out, "anomaly.nc")
    head = run(["ncdump", "-h", nc]).stdout
    for want in (':featureType = "trajectory"', ':Conventions = "CF-1.8, ACDD-1.3"', 'cf_role = "trajectory_id"',
                 'time:units = "seconds since 1970-01-01T00:00:00Z"', 'depth:positive = "down"',
                 'lat:standard_name = "latitude"', 'lon:units = "degrees_east"', "flags:flag_masks = 1, 2, 4, 8, 16",
                 ':time_coverage_start = ', ':geospatial_lat_min = ', ':calibration_b0_value = ',
                 ':processing_filter_length_s = ' + ('' if TRACK else '300'),
                 'anomaly_mgal:ancillary_variables = "sigma_mgal flags"'):
        check(want in head, f"ncdump -h lacks {want}")
    import numpy as np
    import xarray as xr
    import netCDF4
    ds = xr.open_dataset(nc)
    check(ds.dims["obs"] == len(rows), f"xarray: obs = {ds.dims['obs']}, the CSV has {len(rows)}")
    check(np.issubdtype(ds["time"].dtype, np.datetime64), f"xarray decodes time as {ds['time'].dtype}")
    t_csv = np.array([np.datetime64(r["time"].rstrip("Z"), "ns") for r in rows])
    dt = np.abs((ds["time"].values.astype("datetime64[ns]") - t_csv).astype(np.int64))
    check(dt.max() <= 1000, f"time differs from the CSV by up to {dt.max()} ns")
    cols = {"lat": "lat_deg", "lon": "lon_deg", "depth": "depth_m"}
    for name in ("heading_deg", "speed_mps", "g_obs_mgal", "kinematic_mgal", "eotvos_mgal", "gamma_surface_mgal",
                 "free_water_mgal", "tide_mgal", "drift_mgal", "thermal_mgal", "anomaly_mgal", "sigma_mgal",
                 "half_wavelength_m", "line_id", "flags"):
        cols[name] = name
    for var, col in cols.items():
        a = ds[var].values.astype(float)
        e = np.array([num(r[col]) for r in rows])
        if var == "line_id":  # the fill value (no line) decodes as NaN; the CSV says -1
            a = np.where(np.isnan(a), -1.0, a)
        same = (a == e) | (np.isnan(a) & np.isnan(e))
        check(bool(same.all()), f"{var}: {int((~same).sum())} values differ from the CSV's {col}")
        check("units" in ds[var].attrs or var in ("line_id", "flags"), f"{var} has no units")
        check("long_name" in ds[var].attrs, f"{var} has no long_name")
    f = netCDF4.Dataset(nc)
    check(list(f["flags"].flag_masks) == [1 << i for i in range(10)], "flag_masks")  # engine::TrackFlag bits 0..9
    check(len(f["flags"].flag_meanings.split()) == 10, "flag_meanings")
    check(f.featureType == "trajectory", "featureType")
    check("filter:" in f.processing_configuration, "processing_configuration holds the YAML")
    check(f["trajectory"].getValue() == "AUVGRAV" or str(f["trajectory"][...]) == "AUVGRAV", "trajectory id")
    f.close()
else:
    print("unknown tool", TOOL)
    sys.exit(2)

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print(f"{TOOL}: all checks passed on {len(rows)} records")

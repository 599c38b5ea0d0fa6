#!/usr/bin/env bash
# Error statistics of a track against the truth with its stated sigma: RMS, mean, max |e| and the fraction of
# points whose |error| is within 1σ and 2σ (σ = anomaly.csv's sigma_mgal), overall and for the points not
# flagged calibration provisional (256) / tilt leak (128).
#   tools/track-coverage.sh ANOMALY.csv ERRORS.csv      (ERRORS.csv from `auvgrav evaluate --errors-out`)
# The two files are joined on the time column (the errors are the points evaluate compared).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 anomaly.csv errors.csv" >&2; exit 2; }
awk -F, '
  FNR == 1 {
    for (i = 1; i <= NF; ++i) col[FILENAME, $i] = i
    if (FILENAME == ARGV[1]) { s = col[FILENAME, "sigma_mgal"]; if (!s) { print ARGV[1] ": no sigma_mgal column" > "/dev/stderr"; exit 1 } }
    else { e = col[FILENAME, "error_mgal"]; f = col[FILENAME, "flags"]; if (!e || !f) { print ARGV[2] ": no error_mgal/flags column" > "/dev/stderr"; exit 1 } }
    next
  }
  FILENAME == ARGV[1] { sigma[$1] = $s; next }
  {
    if (!($1 in sigma)) { ++unmatched; next }
    err = $e + 0; sg = sigma[$1] + 0; fl = $f + 0; a = err < 0 ? -err : err
    add("all", err, a, sg)
    if (int(fl / 256) % 2 == 0 && int(fl / 128) % 2 == 0) add("clean", err, a, sg)
  }
  function add(k, err, a, sg) {
    n[k]++; sum[k] += err; ss[k] += err * err; if (a > mx[k]) mx[k] = a
    if (a <= sg) in1[k]++
    if (a <= 2 * sg) in2[k]++
  }
  END {
    if (unmatched) printf "warning: %d error points without a track time\n", unmatched > "/dev/stderr"
    split("all clean", ks, " ")
    label["all"] = "all compared points"
    label["clean"] = "without calibration-provisional (256) and tilt-leak (128) points"
    for (j = 1; j <= 2; ++j) {
      k = ks[j]
      if (!n[k]) { printf "%s: none\n", label[k]; continue }
      printf "%s: n %d, RMS %.3f mGal, mean %.3f mGal, max |e| %.3f mGal, within 1 sigma %.1f %%, within 2 sigma %.1f %%\n",
        label[k], n[k], sqrt(ss[k] / n[k]), sum[k] / n[k], mx[k], 100 * in1[k] / n[k], 100 * in2[k] / n[k]
    }
  }' "$1" "$2"

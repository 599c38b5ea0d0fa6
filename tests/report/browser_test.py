#!/usr/bin/env python3
"""The HTML QC report in a real browser (issue 15): headless Chromium (Debian's `chromium`) opens the
report of a small simulated survey with the network off, and this checks that

  - nothing was fetched but the file itself (every request is logged; the page's Content-Security-Policy
    forbids the network, the browser is offline and, where `unshare -n` works, has no network at all);
  - there are no console errors, exceptions or CSP violations;
  - every section expected for a scenario run is there, and every plot rendered: each section has its
    canvases (Chart.js charts, the Leaflet map's canvas), each canvas has a size and drawn pixels, and
    Chart.js counts as many charts as the report says it made;
  - a screenshot of each section is written (OUT/report-<section>.png).

It speaks the Chrome DevTools Protocol over --remote-debugging-pipe (NUL-separated JSON on fds 3 and 4:
no websocket, Python standard library only).

usage: browser_test.py AUVGRAV_BIN SCENARIO.yaml OUT_DIR [--chromium PATH]
"""
import json
import os
import shutil
import subprocess
import sys
import time
import base64
import fcntl

EXPECTED_SECTIONS = ["overview", "map", "profile", "corrections", "calibration", "psd", "evaluation", "crossovers", "run"]
# Minimum canvases per section (charts + the map's canvas renderer).
MIN_CANVASES = {"map": 1, "profile": 2, "corrections": 6, "calibration": 1, "psd": 1, "evaluation": 3, "crossovers": 1}


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


class Cdp:
    def __init__(self, proc, to_browser, from_browser):
        self.proc, self.w, self.r = proc, to_browser, from_browser
        self.next_id, self.buf, self.events = 1, b"", []

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            if time.time() > deadline:
                fail("no answer from Chromium within the time limit")
            chunk = os.read(self.r, 1 << 20)
            if not chunk:
                fail("Chromium closed the DevTools pipe (exit code %s)" % self.proc.poll())
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, params=None, session=None, timeout=30):
        mid = self.next_id
        self.next_id += 1
        m = {"id": mid, "method": method, "params": params or {}}
        if session:
            m["sessionId"] = session
        os.write(self.w, json.dumps(m).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            msg = self._read_message(deadline)
            if msg.get("id") == mid:
                if "error" in msg:
                    fail("%s: %s" % (method, msg["error"]))
                return msg.get("result", {})
            self.events.append(msg)


def main():
    args = sys.argv[1:]
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    if "--chromium" in args:
        i = args.index("--chromium")
        chromium = args[i + 1]
        del args[i:i + 2]
    if len(args) != 3:
        fail(__doc__)
    auvgrav, scenario, out = args
    if not os.path.exists(chromium):
        fail("chromium not found (Debian package `chromium`, tools/install-deps.sh)")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    t_start = time.time()

    # A small survey: 2 lines, without the 72-h bench prior (keeps the test well under a minute).
    mission = os.path.join(out, "mission")
    r = subprocess.run([auvgrav, "scenario", "run", scenario, "--seed", "3", "--set", "plan.2.lawnmower.lines=2",
                        "--set", "process.calibration.prior_scenario=", "--out", mission],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        fail("scenario run failed: " + r.stderr)
    # A crossovers.csv in the format `auvgrav crossovers` writes (lat_deg, lon_deg, coe_mgal, coe_after_mgal
    # among its columns), at three of the track's own positions: the crossovers section must render too.
    with open(os.path.join(mission, "track", "anomaly.csv")) as f:
        rows = [l.rstrip("\n").split(",") for l in f]
    head, rows = rows[0], rows[1:]
    ila, ilo = head.index("lat_deg"), head.index("lon_deg")
    os.makedirs(os.path.join(mission, "crossovers"))
    with open(os.path.join(mission, "crossovers", "crossovers.csv"), "w") as f:
        f.write("line_1,line_2,time_1,time_2,lon_deg,lat_deg,coe_mgal,mean_mgal,coe_after_mgal,weight\n")
        for k, (a, b) in enumerate([(0.3, 0.12), (0.5, -0.2), (0.7, 0.05)]):
            r = rows[int(k * len(rows) / 3 + len(rows) / 6)]
            f.write("0,1,,,%s,%s,%g,1.0,%g,1\n" % (r[ilo], r[ila], a, b))
    html = os.path.join(out, "report.html")
    r = subprocess.run([auvgrav, "report", mission, "--out", html, "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        fail("auvgrav report failed: " + r.stderr)
    rep = json.loads(r.stdout)
    sections = rep["sections"].split()
    for s in EXPECTED_SECTIONS:
        if s not in sections:
            fail("auvgrav report did not make section %s (made: %s)" % (s, sections))
    print("report: %d bytes, sections %s" % (rep["bytes"], " ".join(sections)))

    # Chromium, offline. `unshare -n` gives it a network namespace with nothing in it (root only).
    profile = os.path.join(out, "chromium-profile")
    cmd = [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
           "--user-data-dir=" + profile, "--no-first-run", "--no-default-browser-check", "--disable-extensions",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--disable-default-apps", "--hide-scrollbars", "--window-size=1300,900", "about:blank"]
    isolated = False
    if shutil.which("unshare") and subprocess.run(["unshare", "-n", "true"], capture_output=True).returncode == 0:
        cmd = ["unshare", "-n"] + cmd
        isolated = True
    to_r, to_w = os.pipe()      # we write commands → Chromium reads fd 3
    from_r, from_w = os.pipe()  # Chromium writes fd 4 → we read
    hi_r = fcntl.fcntl(to_r, fcntl.F_DUPFD, 10)  # above 3 and 4, so the dup2s below cannot clobber each other
    hi_w = fcntl.fcntl(from_w, fcntl.F_DUPFD, 10)
    def child_fds():
        os.dup2(hi_r, 3)
        os.dup2(hi_w, 4)
    proc = subprocess.Popen(cmd, pass_fds=(3, 4), preexec_fn=child_fds, stdout=subprocess.DEVNULL,
                            stderr=open(os.path.join(out, "chromium.log"), "w"), close_fds=True)
    for fd in (to_r, from_w, hi_r, hi_w):
        os.close(fd)
    cdp = Cdp(proc, to_w, from_r)
    try:
        target = cdp.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        sid = cdp.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for d in ("Page", "Runtime", "Log", "Network"):
            cdp.call(d + ".enable", session=sid)
        cdp.call("Network.emulateNetworkConditions", {"offline": True, "latency": 0, "downloadThroughput": -1,
                                                      "uploadThroughput": -1}, session=sid)
        cdp.call("Emulation.setDeviceMetricsOverride", {"width": 1300, "height": 900, "deviceScaleFactor": 1,
                                                        "mobile": False}, session=sid)
        url = "file://" + os.path.abspath(html)
        cdp.call("Page.navigate", {"url": url}, session=sid)
        deadline = time.time() + 30
        state = None
        while time.time() < deadline:
            v = cdp.call("Runtime.evaluate", {"expression": "JSON.stringify(window.auvgravReport || null)",
                                              "returnByValue": True}, session=sid)
            state = json.loads(v["result"].get("value") or "null")
            if state and state.get("ready"):
                break
            time.sleep(0.2)
        if not state or not state.get("ready"):
            fail("the report did not finish rendering within 30 s: %s" % state)
        time.sleep(0.3)  # let late console messages arrive
        cdp.call("Runtime.evaluate", {"expression": "1"}, session=sid)

        # Console errors, exceptions, CSP violations, requests.
        errors, requests = [], []
        for e in cdp.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                errors.append("console.%s: %s" % (p["type"], " ".join(str(a.get("value", a.get("description"))) for a in p.get("args", []))))
            elif m == "Runtime.exceptionThrown":
                errors.append("exception: " + json.dumps(p.get("exceptionDetails", {}))[:500])
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                errors.append("log: " + p["entry"].get("text", ""))
            elif m == "Network.requestWillBeSent":
                requests.append(p["request"]["url"])
        errors += ["report: " + x for x in state.get("errors", [])]
        if errors:
            fail("errors in the browser:\n  " + "\n  ".join(errors))
        foreign = [u for u in requests if u != url and not u.startswith("data:")]
        if foreign:
            fail("the report asked for something besides itself: %s" % foreign)
        print("browser: no console errors; requests: %d (the file itself%s)" %
              (len(requests), "; network namespace without network" if isolated else "; offline emulation"))

        # Every plot rendered: canvases per section, each with a size and drawn pixels.
        probe = r"""JSON.stringify((function () {
          var out = {sections: {}, chartjs: Object.keys(Chart.instances).length, svg: document.querySelectorAll('svg').length};
          document.querySelectorAll('section.sec').forEach(function (s) {
            var cs = s.querySelectorAll('canvas'), drawn = 0, sized = 0;
            cs.forEach(function (c) {
              if (c.width > 20 && c.height > 20) sized++;
              try {
                var d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data, n = 0;
                for (var i = 3; i < d.length; i += 4 * 7) if (d[i] > 0) n++;
                if (n > 50) drawn++;
              } catch (e) {}
            });
            var r = s.getBoundingClientRect();
            out.sections[s.id.replace('sec-', '')] = {canvases: cs.length, sized: sized, drawn: drawn,
              x: r.left + window.scrollX, y: r.top + window.scrollY, w: r.width, h: r.height};
          });
          return out;
        })())"""
        v = cdp.call("Runtime.evaluate", {"expression": probe, "returnByValue": True}, session=sid)
        info = json.loads(v["result"]["value"])
        secs = info["sections"]
        for s in EXPECTED_SECTIONS:
            if s not in secs:
                fail("section %s is not in the page (page has %s)" % (s, list(secs)))
        total = 0
        for s, n in MIN_CANVASES.items():
            c = secs[s]
            if c["canvases"] < n or c["sized"] != c["canvases"] or c["drawn"] != c["canvases"]:
                fail("section %s: %d canvases (need >= %d), %d with a size, %d with drawn pixels" %
                     (s, c["canvases"], n, c["sized"], c["drawn"]))
        for s, c in secs.items():
            total += c["canvases"]
        if info["chartjs"] != state["charts"] or state["maps"] != 1:
            fail("Chart.js has %d charts, the report made %d; maps %d" % (info["chartjs"], state["charts"], state["maps"]))
        if total != info["chartjs"] + state["maps"]:
            fail("%d canvases, but %d charts + %d map" % (total, info["chartjs"], state["maps"]))
        print("plots: %d canvases rendered (%d Chart.js charts, %d map), %d svg" % (total, info["chartjs"], state["maps"], info["svg"]))

        # A screenshot of each section.
        for s, c in secs.items():
            shot = cdp.call("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True,
                                                       "clip": {"x": c["x"], "y": c["y"], "width": c["w"], "height": c["h"], "scale": 1}},
                            session=sid)
            data = base64.b64decode(shot["data"])
            if len(data) < 2000:
                fail("screenshot of %s is only %d bytes" % (s, len(data)))
            with open(os.path.join(out, "report-%s.png" % s), "wb") as f:
                f.write(data)
        print("screenshots: %s" % ", ".join("report-%s.png" % s for s in secs))
        try:
            cdp.call("Browser.close", timeout=5)
        except SystemExit:
            pass
    finally:
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        shutil.rmtree(profile, ignore_errors=True)
        shutil.rmtree(mission, ignore_errors=True)
    print("browser test passed in %.1f s" % (time.time() - t_start))
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()

/* auvgrav QC report: renders the data inlined by `auvgrav report` (io/report/src/html_report.cpp) with
 * Chart.js (charts, canvas) and Leaflet (the map, no tiles: offline). Inlined into every report at build
 * time (cmake/embed-report-assets.cmake). Status for tests and tools: window.auvgravReport =
 * {ready, sections, charts, maps, errors}. "#only=ID" in the address shows one section alone. */
(function () {
  'use strict';
  var status = { ready: false, sections: [], charts: 0, maps: 0, errors: [] };
  window.auvgravReport = status;
  window.addEventListener('error', function (e) { status.errors.push(String(e.message || e)); });

  var D = JSON.parse(document.getElementById('auvgrav-data').textContent);
  var app = document.getElementById('app');
  var only = (location.hash.match(/only=([a-z]+)/) || [])[1];
  if (only) document.body.classList.add('only');

  // ------------------------------------------------------------------ helpers
  function el(tag, attrs, children) {
    var e = document.createElement(tag);
    if (attrs) for (var k in attrs) {
      if (k === 'text') e.textContent = attrs[k];
      else if (k === 'class') e.className = attrs[k];
      else e.setAttribute(k, attrs[k]);
    }
    (children || []).forEach(function (c) { if (c) e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c); });
    return e;
  }
  function fmt(v, d) {
    if (v === null || v === undefined || (typeof v === 'number' && !isFinite(v))) return '—';
    if (typeof v !== 'number') return String(v);
    if (d === undefined) d = 4;
    var a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e7)) return v.toExponential(3);
    return String(parseFloat(v.toFixed(d)));
  }
  function pct(v) { return (v === null || v === undefined) ? '—' : (100 * v).toFixed(1) + ' %'; }
  function kvTable(rows) {
    var t = el('table', { class: 'kv' });
    rows.forEach(function (r) { t.appendChild(el('tr', null, [el('td', { text: r[0] }), el('td', { class: 'num', text: r[1] })])); });
    return t;
  }
  function table(head, rows) {
    var t = el('table', { class: 'tab' });
    t.appendChild(el('tr', null, head.map(function (h) { return el('th', { text: h }); })));
    rows.forEach(function (r) { t.appendChild(el('tr', null, r.map(function (c) { return el('td', { text: c }); }))); });
    return t;
  }
  function xy(xs, ys) {
    var out = new Array(xs.length);
    for (var i = 0; i < xs.length; i++) out[i] = { x: xs[i], y: ys[i] };
    return out;
  }
  function utc(h) { return new Date(D.meta.t0_ms + h * 3.6e6).toISOString().replace('.000Z', 'Z'); }
  var sections = [];
  function section(id, title, note) {
    var s = el('section', { class: 'sec', id: 'sec-' + id });
    s.appendChild(el('h2', { text: title }));
    if (note) s.appendChild(el('p', { class: 'note', text: note }));
    sections.push({ id: id, title: title, node: s });
    status.sections.push(id);
    return s;
  }
  function canvasBox(cls) {
    var box = el('div', { class: 'chart' + (cls ? ' ' + cls : '') });
    var c = el('canvas');
    box.appendChild(c);
    return { box: box, canvas: c };
  }
  var pending = [];  // charts are created once their canvas is in the document
  function chart(parent, cls, config) {
    var cb = canvasBox(cls);
    parent.appendChild(cb.box);
    pending.push(function () {
      config.options = Object.assign({ animation: false, responsive: true, maintainAspectRatio: false, normalized: true }, config.options || {});
      new Chart(cb.canvas, config);
      status.charts++;
    });
  }
  function logTicks(v) { var e = Math.log10(v); return Math.abs(e - Math.round(e)) < 1e-6 ? '1e' + Math.round(e) : ''; }
  function axis(title, extra) { return Object.assign({ type: 'linear', title: { display: true, text: title } }, extra || {}); }
  var C = { anomaly: '#1f5fa8', band: 'rgba(31,95,168,0.18)', flag: '#c0392b', x: '#e07b00', y: '#2e8b57', z: '#7b3fb3', v: '#1f5fa8', rest: '#111', floor: '#b3261e' };
  var timeTitle = 'hours since ' + D.meta.t0;
  var tooltipTime = { callbacks: { title: function (items) { return items.length ? utc(items[0].parsed.x) : ''; } } };
  function line(label, data, color, extra) {
    return Object.assign({ label: label, data: data, borderColor: color, backgroundColor: color, borderWidth: 1.2, pointRadius: 0, spanGaps: false }, extra || {});
  }

  // Colour scale (viridis stops) for anomalies and COEs.
  var stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function colour(t) {
    t = Math.max(0, Math.min(1, t));
    var p = t * (stops.length - 1), i = Math.min(Math.floor(p), stops.length - 2), f = p - i;
    var a = stops[i], b = stops[i + 1];
    return 'rgb(' + [0, 1, 2].map(function (k) { return Math.round(a[k] + f * (b[k] - a[k])); }).join(',') + ')';
  }
  function flagText(f) {
    var n = [];
    D.flag_names.forEach(function (name, b) { if (f & (1 << b)) n.push(name); });
    return n.join(', ');
  }

  // ------------------------------------------------------------------ header, overview
  var T = D.track;
  var header = el('header', { class: 'top' }, [el('h1', { text: 'auvgrav QC report — ' + D.meta.title }),
    el('div', { class: 'sub', text: D.meta.t0 + ' → ' + D.meta.t_end + ' · ' + D.meta.dir + ' · made ' + D.meta.generated + ' by auvgrav ' + D.meta.auvgrav_version })]);
  var toc = el('nav', { class: 'toc' });
  var main = el('main');

  var ov = section('overview', 'Overview');
  var cards = el('div', { class: 'cards' });
  function card(k, v) { cards.appendChild(el('div', { class: 'card' }, [el('div', { class: 'v', text: v }), el('div', { class: 'k', text: k })])); }
  card('output points', String(T.n));
  card('flagged (not static)', T.flagged + ' (' + (100 * T.flagged / Math.max(1, T.n)).toFixed(1) + ' %)');
  card('duration', fmt((T.t_h.length ? T.t_h[T.t_h.length - 1] : 0), 2) + ' h');
  card('track length', fmt(T.length_km, 2) + ' km');
  card('half-wavelength resolution', fmt(T.half_wavelength_m, 0) + ' m');
  card('median σ', fmt(T.sigma_median_mgal, 3) + ' mGal');
  if (D.evaluation) {
    card('RMS error vs truth', fmt(D.evaluation.stats.rms_mgal, 3) + ' mGal');
    card('within 1σ / 2σ', pct(D.evaluation.stats.within_1sigma_fraction) + ' / ' + pct(D.evaluation.stats.within_2sigma_fraction));
  }
  ov.appendChild(cards);
  if (D.warnings.length) {
    ov.appendChild(el('h3', { text: 'Warnings' }));
    ov.appendChild(el('ul', { class: 'warn' }, D.warnings.map(function (w) { return el('li', { text: w }); })));
  }
  if (D.missing.length) {
    ov.appendChild(el('h3', { text: 'Not in this report' }));
    ov.appendChild(el('ul', { class: 'missing' }, D.missing.map(function (w) { return el('li', { text: w }); })));
  }
  ov.appendChild(el('p', { class: 'note', text: 'Display: series longer than ' + D.meta.max_points + ' points keep the minimum and maximum of each of ' +
    (D.meta.max_points / 2) + ' buckets of consecutive points (spikes stay visible); the anomaly profile shows ' + T.shown + ' of ' + T.n +
    ' points. Charts: Chart.js, map: Leaflet (no tiles), both inlined. "#only=ID" after the file name shows one section.' }));

  // ------------------------------------------------------------------ map
  var mapNode = null;
  if (D.map) {
    var ms = section('map', 'Track coloured by anomaly',
      'Colour: anomaly, mGal, scaled to the 2nd–98th percentile of the unflagged outputs. Black rings: flagged outputs (any flag but static; hover for the flags). Blue: ties; green: rest periods' +
      (D.crossovers ? '; squares: crossovers, coloured by COE.' : '.'));
    mapNode = el('div', { id: 'map' });
    ms.appendChild(mapNode);
  }

  // ------------------------------------------------------------------ profile
  var ps = section('profile', 'Anomaly profile',
    'Anomaly with its ±1σ band (the track\'s own sigma_mgal) against time and along-track distance; red: flagged outputs. Resolution (half-wavelength, speed × filter length / 2): ' +
    fmt(T.half_wavelength_m, 0) + ' m, drawn as the black bar on the distance plot.');
  var F = D.flagged;
  var pad = 0.05 * ((T.y_hi - T.y_lo) || 1);
  var yRange = (T.y_lo !== null && T.y_hi !== null) ? { min: T.y_lo - pad, max: T.y_hi + pad } : {};
  var beyond = 0;
  for (var bi = 0; bi < F.anomaly.length; bi++) if (F.anomaly[bi] !== null && (F.anomaly[bi] < yRange.min || F.anomaly[bi] > yRange.max)) beyond++;
  if (beyond) ps.appendChild(el('p', { class: 'note', text: 'The y axis spans the unflagged outputs and their band: ' + beyond + ' flagged output(s) (e.g. filter edges) lie beyond it.' }));
  chart(ps, 'tall', {
    type: 'line',
    data: { datasets: [
      line('−1σ', xy(T.t_h, T.lo), 'rgba(0,0,0,0)', { fill: false }),
      line('+1σ', xy(T.t_h, T.hi), 'rgba(0,0,0,0)', { fill: '-1', backgroundColor: C.band }),
      line('anomaly, mGal', xy(T.t_h, T.anomaly), C.anomaly),
      line('flagged (' + F.total + ')', xy(F.t_h, F.anomaly), C.flag, { showLine: false, pointRadius: 2.5, pointStyle: 'triangle' })] },
    options: { parsing: false, scales: { x: axis(timeTitle), y: axis('anomaly, mGal', yRange) },
      plugins: { legend: { labels: { filter: function (i) { return i.text.charAt(0) !== '−' && i.text.charAt(0) !== '+'; } } },
        tooltip: { callbacks: { title: tooltipTime.callbacks.title, afterLabel: function (c) { return c.datasetIndex === 3 ? flagText(F.flags[c.dataIndex]) : ''; } } } } }
  });
  var ymin = T.y_lo;
  var d0 = T.dist_km.length ? T.dist_km[0] : 0;
  var hwKm = (T.half_wavelength_m || 0) / 1000;
  chart(ps, 'tall', {
    type: 'line',
    data: { datasets: [
      line('−1σ', xy(T.dist_km, T.lo), 'rgba(0,0,0,0)', { fill: false }),
      line('+1σ', xy(T.dist_km, T.hi), 'rgba(0,0,0,0)', { fill: '-1', backgroundColor: C.band }),
      line('anomaly, mGal', xy(T.dist_km, T.anomaly), C.anomaly),
      line('flagged', xy(F.dist_km, F.anomaly), C.flag, { showLine: false, pointRadius: 2.5, pointStyle: 'triangle' }),
      line('half-wavelength ' + fmt(T.half_wavelength_m, 0) + ' m', [{ x: d0, y: ymin }, { x: d0 + hwKm, y: ymin }], '#000', { borderWidth: 5 })] },
    options: { parsing: false, scales: { x: axis('along-track distance, km'), y: axis('anomaly, mGal', yRange) },
      plugins: { legend: { labels: { filter: function (i) { return i.text.charAt(0) !== '−' && i.text.charAt(0) !== '+'; } } } } }
  });
  var fcRows = [];
  D.flag_names.forEach(function (n) { if (T.flag_counts[n]) fcRows.push([n, String(T.flag_counts[n])]); });
  if (fcRows.length) { ps.appendChild(el('h3', { text: 'Flags (outputs carrying each)' })); ps.appendChild(table(['flag', 'outputs'], fcRows)); }

  // ------------------------------------------------------------------ corrections
  var cs = section('corrections', 'Correction terms',
    'Each term as the amount added to the anomaly (anomaly = g_obs + eotvos + free_water − gamma_surface + tide − drift − thermal; kinematic is already removed from g_obs and shown as removed), mGal.');
  var grid = el('div', { class: 'grid3' });
  cs.appendChild(grid);
  var names = { kinematic_mgal: 'kinematic (removed)', eotvos_mgal: 'Eötvös', free_water_mgal: 'free-water', tide_mgal: 'tide (Longman)', drift_mgal: 'drift (subtracted)', thermal_mgal: 'thermal (subtracted)' };
  Object.keys(names).forEach(function (k, i) {
    var s = D.corrections[k];
    if (!s) return;
    chart(grid, 'small', { type: 'line', data: { datasets: [line(names[k] + ', mGal', xy(s.t_h, s.y), ['#1f5fa8', '#e07b00', '#2e8b57', '#7b3fb3', '#b3261e', '#555'][i])] },
      options: { parsing: false, scales: { x: axis('h since start'), y: axis('mGal') }, plugins: { tooltip: tooltipTime } } });
  });

  // ------------------------------------------------------------------ calibration
  if (D.calibration) {
    var K = D.calibration;
    var cal = section('calibration', 'Calibration',
      'Sensor-error model g_meas − g_true = b0 + b1·(t − t0) + c·(T − T_ref) + d·dT/dt + a·(1 − e^(−(t − t0)/τ)). ' + (K.source ? 'Source: ' + K.source + '.' : ''));
    cal.appendChild(table(['parameter', 'value', '1σ', 'unit', 'estimated', 'source'], (K.parameters || []).map(function (p) {
      return [p.name, fmt(p.value, 5), fmt(p.sigma, 5), p.unit, p.estimated ? 'yes' : 'no', p.source];
    })));
    cal.appendChild(kvTable([['fit', K.fit || '—'], ['t0', K.file_t0 || '—'], ['T_ref, °C', fmt(K.t_ref_degC, 3)], ['residual RMS, mGal', fmt(K.residual_rms_mgal, 4)],
      ['observations', fmt(K.n_observations, 0)], ['down-weighted', fmt(K.n_downweighted, 0)]]));
    if (K.file_data_used) cal.appendChild(el('p', { class: 'note', text: 'Data used: ' + K.file_data_used }));
    if (K.warnings && K.warnings.length) cal.appendChild(el('ul', { class: 'warn' }, K.warnings.map(function (w) { return el('li', { text: w }); })));
    if (K.prior) {
      cal.appendChild(el('h3', { text: 'Prior (bench) calibration' }));
      cal.appendChild(el('p', { class: 'note', text: K.prior.file + ', t0 ' + K.prior.t0 + ', residual RMS ' + fmt(K.prior.residual_rms_mgal, 4) + ' mGal. ' + (K.prior.data_used || '') }));
      cal.appendChild(table(['parameter', 'value', '1σ', 'estimated'], K.prior.parameters.map(function (p) {
        return [p.name, fmt(p.value, 5), fmt(p.sigma, 5), p.estimated ? 'yes' : 'no'];
      })));
    }
    var tr = (K.tie_residuals || []).filter(function (t) { return t.n > 0; });
    if (tr.length) {
      cal.appendChild(el('h3', { text: 'Tie residuals' }));
      cal.appendChild(el('p', { class: 'note', text: 'g at the sensor from the track (g_obs + Eötvös + tide − drift − thermal) − the tie\'s g, for the outputs in each tie window less ' +
        K.tie_residual_margin_s + ' s at both ends (filter edges left out), against minutes into the window.' }));
      var cols = ['#1f5fa8', '#e07b00', '#2e8b57', '#7b3fb3', '#b3261e'];
      chart(cal, '', { type: 'line', data: { datasets: tr.map(function (t, i) {
        var t0 = t.t_h.length ? t.t_h[0] : 0;
        return line(t.label + ' (' + t.start + ', mean ' + fmt(t.mean_mgal, 3) + ', RMS ' + fmt(t.rms_mgal, 3) + ' mGal)',
          t.t_h.map(function (h, j) { return { x: (h - t0) * 60, y: t.r[j] }; }), cols[i % cols.length], { pointRadius: 1.5 });
      }) }, options: { parsing: false, scales: { x: axis('minutes into the window'), y: axis('residual, mGal') } } });
      cal.appendChild(table(['tie', 'window', 'g, mGal', 'σ, mGal', 'outputs', 'mean, mGal', 'RMS, mGal'], (K.tie_residuals || []).map(function (t) {
        return [t.label, t.start + ' – ' + t.end, fmt(t.g_mgal, 3), fmt(t.sigma_mgal, 3), String(t.n), fmt(t.mean_mgal, 4), fmt(t.rms_mgal, 4)];
      })));
    } else if (K.tie_note) {
      cal.appendChild(el('p', { class: 'note', text: 'Ties: ' + K.tie_note + '.' }));
    }
    if (K.static_periods && K.static_periods.length) {
      cal.appendChild(el('h3', { text: 'Static periods' }));
      cal.appendChild(table(['start', 'end', 'source', 'used', 'site', 'bins', 'depth, m', 'note'], K.static_periods.map(function (p) {
        return [p.start, p.end, p.source, p.used ? 'yes' : 'no', String(p.site), String(p.bins), fmt(p.depth_m, 1), p.note || ''];
      })));
      if (K.static_residuals.length) {
        chart(cal, '', { type: 'line', data: { datasets: K.static_residuals.map(function (s, i) {
          return line(s.label + ' RMS ' + fmt(s.rms_mgal, 3) + ' mGal', xy(s.t_h, s.r), ['#1f5fa8', '#e07b00', '#2e8b57', '#7b3fb3', '#b3261e'][i % 5], { pointRadius: 1 });
        }) }, options: { parsing: false, scales: { x: axis(timeTitle), y: axis('g at the sensor − its mean over the rest, mGal') }, plugins: { tooltip: tooltipTime } } });
      }
    }
  }

  // ------------------------------------------------------------------ PSD
  if (D.psd) {
    var P = D.psd;
    var pss = section('psd', 'Power spectral density (gravity vector and axes)',
      'Welch, as scipy.signal.welch: periodic Hann window, ' + P.nperseg + '-sample segments (' + fmt(P.segment_s, 0) + ' s) with ' + P.noverlap + ' overlapping (' +
      fmt(100 * P.noverlap / P.nperseg, 0) + ' %), segment mean removed, one-sided density in m²/s⁴/Hz (right axis: dB re 1 (m/s²)²/Hz), ' + P.segments +
      ' segments at ' + fmt(P.fs_hz, 3) + ' Hz; segments never span a gap. The noise floor is the median PSD over ' + fmt(P.band_hz[0], 3) + '–' + fmt(P.band_hz[1], 3) +
      ' Hz. As the seed\'s Fig. 3 (the vector at rest: microseismic peak and noise floor).');
    var ds = [], pmin = Infinity, pmax = 0;
    function addPsd(label, f, p, color, extra) {
      p.forEach(function (v) { if (v > 0) { pmin = Math.min(pmin, v); pmax = Math.max(pmax, v); } });
      ds.push(line(label, f.map(function (x, i) { return { x: x, y: p[i] > 0 ? p[i] : null }; }), color, extra));
    }
    ['x', 'y', 'z', 'v'].forEach(function (a) { if (P.axes[a]) addPsd((a === 'v' ? 'V (gravity vector)' : a.toUpperCase()) + ', whole record', P.f_hz, P.axes[a].psd, C[a], a === 'v' ? { borderWidth: 1.8 } : { borderWidth: 0.8 }); });
    var floorOf = P.rest ? P.rest : P;
    if (P.rest) addPsd('V ' + P.rest.label, P.rest.f_hz, P.rest.axes.v.psd, C.rest, { borderWidth: 1.5 });
    var fl = floorOf.axes.v.floor;
    if (fl > 0) ds.push(line('noise floor of V' + (P.rest ? ' during the tie' : '') + ': ' + fl.toExponential(2) + ' m²/s⁴/Hz = ' + fmt(floorOf.axes.v.floor_db, 1) + ' dB (' +
      Math.sqrt(fl).toExponential(2) + ' m/s²/√Hz)', [{ x: floorOf.band_hz[0], y: fl }, { x: floorOf.band_hz[1], y: fl }], C.floor, { borderWidth: 3, borderDash: [6, 4] }));
    var lmin = Math.pow(10, Math.floor(Math.log10(pmin))), lmax = Math.pow(10, Math.ceil(Math.log10(pmax)));
    chart(pss, 'tall', { type: 'line', data: { datasets: ds }, options: { parsing: false, scales: {
      x: axis('frequency, Hz', { type: 'logarithmic', ticks: { callback: logTicks } }),
      y: axis('PSD, m²/s⁴/Hz', { type: 'logarithmic', min: lmin, max: lmax, ticks: { callback: logTicks } }),
      db: axis('dB re 1 (m/s²)²/Hz', { position: 'right', min: 10 * Math.log10(lmin), max: 10 * Math.log10(lmax), grid: { drawOnChartArea: false } }) } } });
    var rows = [];
    ['x', 'y', 'z', 'v'].forEach(function (a) { if (P.axes[a]) rows.push([a, P.axes[a].floor.toExponential(3), fmt(P.axes[a].floor_db, 1), P.axes[a].rms_mps2.toExponential(3)]); });
    if (P.rest) rows.push(['v during the tie', P.rest.axes.v.floor.toExponential(3), fmt(P.rest.axes.v.floor_db, 1), P.rest.axes.v.rms_mps2.toExponential(3)]);
    pss.appendChild(table(['axis', 'noise floor, m²/s⁴/Hz', 'dB re 1 (m/s²)²/Hz', 'RMS in segments, m/s²'], rows));
    pss.appendChild(el('p', { class: 'note', text: 'Inputs: ' + P.inputs.join(', ') + '; ' + P.time_first + ' – ' + P.time_last + ', ' + P.breaks + ' segment break(s). The same numbers: auvgrav psd --triax … --axis all.' }));
  }

  // ------------------------------------------------------------------ evaluation
  if (D.evaluation) {
    var E = D.evaluation, S = E.stats;
    var es = section('evaluation', 'Evaluation against truth',
      'Error = track anomaly − truth anomaly through the same output filter (auvgrav evaluate), truth: ' + E.truth + '. Coverage and drift use the unflagged outputs only.');
    es.appendChild(table(['compared', 'mean', 'RMS', 'std', 'max |e|', 'RMS w/o tilt leak', 'drift, mGal/day', 'within 1σ (0.683)', 'within 2σ (0.954)', 'RMS(e/σ)'],
      [[String(S.compared), fmt(S.mean_mgal), fmt(S.rms_mgal), fmt(S.std_mgal), fmt(S.max_abs_mgal), fmt(S.rms_without_tilt_leak_mgal),
        fmt(S.drift_mgal_per_day) + ' ± ' + fmt(S.drift_sigma_mgal_per_day), pct(S.within_1sigma_fraction) + ' of ' + S.n_coverage, pct(S.within_2sigma_fraction), fmt(S.sigma_ratio_rms, 3)]]));
    var neg = E.sigma.map(function (s) { return s === null ? null : -s; });
    chart(es, '', { type: 'line', data: { datasets: [
      line('−σ', xy(E.t_h, neg), 'rgba(0,0,0,0)', { fill: false }),
      line('±1σ (track)', xy(E.t_h, E.sigma), 'rgba(0,0,0,0)', { fill: '-1', backgroundColor: C.band }),
      line('error, mGal', xy(E.t_h, E.e), C.flag)] },
      options: { parsing: false, scales: { x: axis(timeTitle), y: axis('error, mGal') }, plugins: { tooltip: tooltipTime,
        legend: { labels: { filter: function (i) { return i.text !== '−σ'; } } } } } });
    var g2 = el('div', { class: 'grid2' });
    es.appendChild(g2);
    function centers(h) { var c = []; for (var i = 0; i + 1 < h.edges.length; i++) c.push(fmt((h.edges[i] + h.edges[i + 1]) / 2, 3)); return c; }
    chart(g2, '', { type: 'bar', data: { labels: centers(E.hist_e_all), datasets: [
      { label: 'all compared', data: E.hist_e_all.counts, backgroundColor: 'rgba(179,38,30,0.35)', barPercentage: 1, categoryPercentage: 1, grouped: false },
      { label: 'unflagged', data: E.hist_e_unflagged.counts, backgroundColor: 'rgba(31,95,168,0.7)', barPercentage: 1, categoryPercentage: 1, grouped: false }] },
      options: { scales: { x: { title: { display: true, text: 'error, mGal (' + (E.hist_e_all.below + E.hist_e_all.above) + ' outputs beyond the range)' } }, y: { title: { display: true, text: 'outputs' } } } } });
    var hz = E.hist_z, w = hz.edges[1] - hz.edges[0], normal = [];
    for (var i = 0; i + 1 < hz.edges.length; i++) { var z = (hz.edges[i] + hz.edges[i + 1]) / 2; normal.push(E.n_z * w * Math.exp(-z * z / 2) / Math.sqrt(2 * Math.PI)); }
    chart(g2, '', { type: 'bar', data: { labels: centers(hz), datasets: [
      { type: 'line', label: 'N(0, 1) if σ is right', data: normal, borderColor: '#000', borderWidth: 1.5, pointRadius: 0 },
      { label: 'e / σ, unflagged (' + E.n_z + ')', data: hz.counts, backgroundColor: 'rgba(31,95,168,0.7)', barPercentage: 1, categoryPercentage: 1 }] },
      options: { scales: { x: { title: { display: true, text: 'error / track σ' } }, y: { title: { display: true, text: 'outputs' } } } } });
  }

  // ------------------------------------------------------------------ budget
  if (D.budget) {
    var B = D.budget;
    var bs = section('budget', 'Error budget',
      'Each source switched off in turn, same seed (scenario run --budget): RMS of (all − without) is that source\'s share. Total RMS ' + fmt(B.total_rms_mgal) +
      ' mGal; root-sum-square ' + fmt(B.rss_mgal) + ' mGal = ' + fmt(B.rss_over_total, 2) + ' × the total.');
    chart(bs, '', { type: 'bar', data: { labels: B.lines.map(function (l) { return l.source; }), datasets: [
      { label: 'RMS of (all − without), mGal', data: B.lines.map(function (l) { return l.diff_rms_mgal; }), backgroundColor: 'rgba(31,95,168,0.7)' },
      { label: 'RMS error without it, mGal', data: B.lines.map(function (l) { return l.rms_without_mgal; }), backgroundColor: 'rgba(224,123,0,0.6)' }] },
      options: { indexAxis: 'y', scales: { x: { title: { display: true, text: 'mGal' } } } } });
    bs.appendChild(table(['source', 'compared', 'RMS(all − without)', 'mean', 'RMS error without'], B.lines.map(function (l) {
      return [l.source, String(l.compared), fmt(l.diff_rms_mgal), fmt(l.diff_mean_mgal), fmt(l.rms_without_mgal)];
    })));
  }

  // ------------------------------------------------------------------ crossovers
  if (D.crossovers) {
    var X = D.crossovers;
    var xs = section('crossovers', 'Crossovers', X.n + ' crossings from ' + X.file + '; COE = line A − line B at the crossing' + (X.hist_after ? ', before and after the adjustment.' : '.') + ' On the map: squares.');
    function xcenters(h) { var c = []; for (var i = 0; i + 1 < h.edges.length; i++) c.push(fmt((h.edges[i] + h.edges[i + 1]) / 2, 3)); return c; }
    var xd = [{ label: 'before', data: X.hist_before.counts, backgroundColor: 'rgba(179,38,30,0.45)', barPercentage: 1, categoryPercentage: 1, grouped: false }];
    if (X.hist_after) xd.push({ label: 'after adjustment', data: X.hist_after.counts, backgroundColor: 'rgba(31,95,168,0.7)', barPercentage: 1, categoryPercentage: 1, grouped: false });
    chart(xs, '', { type: 'bar', data: { labels: xcenters(X.hist_before), datasets: xd }, options: { scales: { x: { title: { display: true, text: 'COE, mGal' } }, y: { title: { display: true, text: 'crossings' } } } } });
    if (X.summary && typeof X.summary === 'object') {
      var rowsX = [];
      Object.keys(X.summary).forEach(function (k) { var v = X.summary[k]; if (typeof v !== 'object') rowsX.push([k, fmt(v)]); });
      xs.appendChild(kvTable(rowsX));
    }
  }

  // ------------------------------------------------------------------ run
  var R = D.run, Sm = R.summary;
  var rs = section('run', 'Run: counters, warnings, configuration', 'From summary.json / summary.txt of ' + D.meta.track_dir + ' (processed by auvgrav ' + D.meta.processed_by + ').');
  if (Sm.samples) {
    var sr = [['triax in', Sm.samples.triax_in], ['triax used', Sm.samples.triax_used], ['nav in', Sm.samples.nav_in], ['nav used', Sm.samples.nav_used],
      ['triax gaps', Sm.samples.triax_gaps], ['nav gaps', Sm.samples.nav_gaps]];
    if (Sm.outputs) sr.push(['outputs', Sm.outputs.points], ['outputs flagged', Sm.outputs.flagged]);
    var g3 = el('div', { class: 'grid3' });
    rs.appendChild(g3);
    var b1 = el('div', null, [el('h3', { text: 'Samples' }), kvTable(sr.map(function (r) { return [r[0], fmt(r[1], 0)]; }))]);
    g3.appendChild(b1);
    var rj = Sm.samples.rejected || {};
    g3.appendChild(el('div', null, [el('h3', { text: 'Rejected by the engine' }), kvTable(Object.keys(rj).map(function (k) { return [k, fmt(rj[k], 0)]; }))]));
    var rd = [];
    ['triax', 'nav'].forEach(function (s) {
      var r = (Sm.readers || {})[s];
      if (!r) return;
      rd.push([s + ' lines read', fmt(r.lines_read, 0)]);
      Object.keys(r.bad_lines || {}).forEach(function (k) { rd.push([s + ' bad: ' + k, fmt(r.bad_lines[k], 0)]); });
    });
    g3.appendChild(el('div', null, [el('h3', { text: 'Rejected lines' }), kvTable(rd)]));
    ['triax', 'nav'].forEach(function (s) {
      var r = (Sm.readers || {})[s];
      if (r && r.messages && r.messages.length) rs.appendChild(el('ul', { class: 'warn' }, r.messages.map(function (m) { return el('li', { text: s + ': ' + m }); })));
    });
  }
  rs.appendChild(el('h3', { text: 'Warnings' }));
  var wl = (Sm.warnings || []).concat((Sm.calibration && Sm.calibration.warnings) || []);
  rs.appendChild(wl.length ? el('ul', { class: 'warn' }, wl.map(function (w) { return el('li', { text: w }); })) : el('p', { class: 'note', text: 'none' }));
  var g4 = el('div', { class: 'grid3' });
  rs.appendChild(g4);
  ['engine', 'filter', 'navigation_noise', 'time_offset_estimate', 'performance'].forEach(function (k) {
    if (!Sm[k]) return;
    g4.appendChild(el('div', null, [el('h3', { text: k.replace(/_/g, ' ') }), kvTable(Object.keys(Sm[k]).map(function (x) { return [x, fmt(Sm[k][x])]; }))]));
  });
  rs.appendChild(el('h3', { text: 'Configuration' }));
  (R.configs || []).forEach(function (c, i) {
    var d = el('details', i === 0 ? { open: '' } : null, [el('summary', { text: c.name }), el('pre', { text: c.text })]);
    rs.appendChild(d);
  });
  if (R.summary_txt) rs.appendChild(el('details', null, [el('summary', { text: 'summary.txt' }), el('pre', { text: R.summary_txt })]));
  rs.appendChild(el('details', null, [el('summary', { text: 'summary.json' }), el('pre', { text: JSON.stringify(Sm, null, 2) })]));
  if (R.checkpoint) rs.appendChild(el('details', null, [el('summary', { text: 'checkpoint.json' }), el('pre', { text: JSON.stringify(R.checkpoint, null, 2) })]));

  // ------------------------------------------------------------------ assemble
  sections.forEach(function (s) {
    toc.appendChild(el('a', { href: '#sec-' + s.id, text: s.title }));
    if (!only || only === s.id) main.appendChild(s.node);
  });
  app.appendChild(header);
  app.appendChild(toc);
  app.appendChild(main);
  pending.forEach(function (f) {
    try { f(); } catch (e) { status.errors.push('chart: ' + e.message); }
  });

  // The map, after its node is in the document (Leaflet measures it).
  if (D.map && document.getElementById('map')) {
    try {
      var M = D.map;
      var map = L.map('map', { preferCanvas: true, attributionControl: false, zoomSnap: 0.25 });
      var lo = T.anomaly_p02, hi = T.anomaly_p98;
      if (!(hi > lo)) { lo = Math.min.apply(null, M.anomaly.filter(isFinite)); hi = lo + 1; }
      var nb = 48, run = [], runBin = -1, bounds = [];
      function flush() { if (run.length > 1) L.polyline(run, { color: colour((runBin + 0.5) / nb), weight: 3, opacity: 0.95 }).addTo(map); }
      for (var j = 0; j < M.lat.length; j++) {
        if (M.lat[j] === null || M.lon[j] === null || M.anomaly[j] === null) { flush(); run = []; runBin = -1; continue; }
        var p = [M.lat[j], M.lon[j]];
        bounds.push(p);
        var bin = Math.max(0, Math.min(nb - 1, Math.floor((M.anomaly[j] - lo) / (hi - lo) * nb)));
        if (bin !== runBin && run.length) { run.push(p); flush(); run = [run[run.length - 1]]; }
        else run.push(p);
        runBin = bin;
      }
      flush();
      for (var q = 0; q < F.lat.length; q++) {
        if (F.lat[q] === null || F.lon[q] === null) continue;
        L.circleMarker([F.lat[q], F.lon[q]], { radius: 3, color: '#000', weight: 1, fill: false })
          .bindTooltip(utc(F.t_h[q]) + ': ' + flagText(F.flags[q]) + ', ' + fmt(F.anomaly[q], 3) + ' mGal').addTo(map);
      }
      (D.markers || []).forEach(function (m) {
        L.circleMarker([m.lat, m.lon], { radius: 7, color: m.rest ? '#1e7b34' : '#1f5fa8', weight: 2, fillOpacity: 0.3 }).bindTooltip(m.label, { permanent: !m.rest, direction: 'right' }).addTo(map);
      });
      if (D.crossovers) {
        var X2 = D.crossovers, xm = 0;
        X2.coe.forEach(function (v) { if (v !== null) xm = Math.max(xm, Math.abs(v)); });
        for (var r = 0; r < X2.lat.length; r++) {
          if (X2.lat[r] === null) continue;
          var d = 0.0001;
          L.rectangle([[X2.lat[r] - d, X2.lon[r] - d], [X2.lat[r] + d, X2.lon[r] + d]], { color: colour(0.5 + 0.5 * (X2.coe[r] || 0) / (xm || 1)), weight: 4 })
            .bindTooltip('COE ' + fmt(X2.coe[r], 3) + ' mGal').addTo(map);
        }
      }
      if (bounds.length) map.fitBounds(bounds, { padding: [20, 20] });
      L.control.scale({ imperial: false }).addTo(map);
      var legend = L.control({ position: 'bottomright' });
      legend.onAdd = function () {
        var g = [];
        for (var s = 0; s <= 10; s++) g.push(colour(s / 10));
        var box = el('div', { class: 'legend-bar' }, [el('div', { text: 'anomaly, mGal' }), el('div', { class: 'grad' }), el('div', { class: 'ends' }, [el('span', { text: fmt(lo, 2) }), el('span', { text: fmt(hi, 2) })])]);
        box.querySelector('.grad').style.background = 'linear-gradient(to right,' + g.join(',') + ')';
        return box;
      };
      legend.addTo(map);
      status.maps++;
    } catch (e) { status.errors.push('map: ' + e.message); }
  }
  status.ready = true;
  document.body.setAttribute('data-report-ready', status.errors.length ? 'errors' : 'ok');
})();

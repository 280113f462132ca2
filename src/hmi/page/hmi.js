// contourd operator page: live state over a WebSocket, plots on <canvas>, actions over POST.
// Plain ES2020, no dependencies, no inline code (the server sends a strict CSP).
'use strict';

(() => {
  const WINDOW_S = 30;              // plot history, in run time seconds
  const BACKOFF_MIN_MS = 500, BACKOFF_MAX_MS = 5000; // reconnect: 0.5 s doubling to 5 s
  const TOKEN_KEY = 'contourd-token';
  const STATES = ['waiting_for_robot', 'ready', 'running', 'fault'];

  // Read by the browser tests; mutated in place, never replaced.
  const hmi = {
    connected: false,
    samples: [],      // sample objects of the last WINDOW_S, oldest first
    received: 0,      // sample messages received in total
    info: null,       // the last info message
    settings: null,   // the last settings message
    sample: null,     // the latest sample
    lastAction: null, // {action, status, ok, message}
    actions: 0,       // action answers received in total
    redraws: 0,
  };
  window.hmi = hmi;

  const $ = (id) => document.getElementById(id);
  const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
  const fix = (v, d) => (isNum(v) ? v.toFixed(d) : '—');
  const str = (v) => (v === undefined || v === null || v === '' ? '—' : String(v));
  // Gains span orders of magnitude: 6 significant digits, no trailing zeros.
  const sig = (v) => (isNum(v) ? String(Number(v.toPrecision(6))) : '—');

  // Only touch the DOM when a text really changes (20 updates/s otherwise thrash layout).
  function setText(id, text) {
    const el = $(id);
    if (el && el.textContent !== text) el.textContent = text;
  }

  function yesNo(id, v) {
    setText(id, v === true ? 'yes' : v === false ? 'no' : '—');
    $(id).classList.toggle('yes', v === true);
    $(id).classList.toggle('no', v === false);
  }

  // ---------- info, settings, sample panels ----------

  function renderInfo(info) {
    setText('version', str(info.version));
    if (typeof info.dry_run === 'boolean') {
      setText('dry-run', info.dry_run ? 'DRY RUN' : 'LIVE');
      $('dry-run').classList.toggle('dry', info.dry_run);
      $('dry-run').classList.toggle('live', !info.dry_run);
    }
    if (!hmi.sample && isNum(info.period_ms)) setText('period', fix(info.period_ms, 1));
    renderActionsEnabled();
  }

  function renderSettings(st) {
    const gains = st.gains || {};
    for (const axis of ['dz', 'theta_x', 'theta_y']) {
      const g = gains[axis] || {};
      for (const k of ['kp', 'ki', 'kd', 'setpoint']) setText(`gain-${axis}-${k}`, sig(g[k]));
    }
    const r = st.reload || {};
    const status = ['none', 'accepted', 'refused'].includes(r.status) ? r.status : str(r.status);
    setText('reload-status', status);
    $('reload-status').className = `reload-status ${status}`;
    setText('reload-at', str(r.at));
    const pre = $('reload-message');
    const msg = typeof r.message === 'string' ? r.message : '';
    pre.textContent = msg;
    pre.hidden = msg === '';
    pre.classList.toggle('refused', status === 'refused');
  }

  function renderSample(s) {
    const state = str(s.state);
    setText('state', state);
    $('state').className = 'badge state' + (STATES.includes(state) ? ` st-${state}` : '');
    setText('run-time', fix(s.t_s, 2));
    setText('cycle', str(s.cycle));
    setText('mode', str(s.mode));
    setText('authority', str(s.authority));
    setText('motion', s.motion === true ? 'on' : s.motion === false ? 'off' : '—');

    const fault = typeof s.fault === 'string' && s.fault !== '' ? s.fault : 'none';
    setText('fault', fault);
    $('panel-fault').classList.toggle('active', fault !== 'none');
    const latched = fault !== 'none' && (isNum(s.fault_t_s) || s.fault_cycle != null);
    setText('fault-since', latched ? `t = ${fix(s.fault_t_s, 2)} s, cycle ${str(s.fault_cycle)}` : '—');

    yesNo('link-connected', s.link_connected);
    setText('robot-seq', str(s.robot_seq));
    setText('behind', str(s.behind));
    $('behind').classList.toggle('warn', isNum(s.behind) && s.behind > 1);

    setText('period', fix(s.period_ms, 1));
    setText('late', fix(s.late_ms, 2));
    setText('late-max', fix(s.late_max_ms, 2));
    setText('overruns', str(s.overruns));
    $('overruns').classList.toggle('warn', isNum(s.overruns) && s.overruns > 0);

    setText('val-dz', `${fix(s.dz_mm, 2)} mm`);
    setText('val-theta-x', `${fix(s.theta_x_deg, 2)}°`);
    setText('val-theta-y', `${fix(s.theta_y_deg, 2)}°`);
    setText('val-s', fix(s.s, 3));
    setText('val-speed', `${fix(s.speed_mm_s, 1)} / ${fix(s.set_speed_mm_s, 1)} mm/s`);
  }

  function onSample(s) {
    hmi.received += 1;
    hmi.sample = s;
    lastSampleAt = performance.now();
    renderSample(s);
    if (!isNum(s.t_s)) return;
    const list = hmi.samples;
    // Run time going backwards means the daemon restarted: the old curve is another run.
    if (list.length && s.t_s < list[list.length - 1].t_s) list.length = 0;
    list.push(s);
    const cut = s.t_s - WINDOW_S;
    let i = 0;
    while (i < list.length && list[i].t_s < cut) i += 1;
    if (i) list.splice(0, i);
    scheduleDraw();
  }

  // ---------- WebSocket with reconnect ----------

  let ws = null, backoff = BACKOFF_MIN_MS, lastSampleAt = 0;

  function setConnected(on) {
    hmi.connected = on;
    setText('connection', on ? 'connected' : 'reconnecting');
    $('connection').classList.toggle('ok', on);
    checkStale();
  }

  function connect() {
    let sock;
    try {
      sock = new WebSocket(`${location.protocol === 'https:' ? 'wss:' : 'ws:'}//${location.host}/ws`);
    } catch (e) {
      // e.g. opened from file:// (no host): keep retrying so the page stays honest.
      retry();
      return;
    }
    ws = sock;
    sock.onopen = () => {
      if (ws !== sock) return;
      backoff = BACKOFF_MIN_MS;
      setConnected(true);
    };
    sock.onmessage = (ev) => { if (ws === sock) onMessage(ev.data); };
    sock.onclose = () => {
      if (ws !== sock) return;
      ws = null;
      setConnected(false);
      retry();
    };
    // onerror is always followed by onclose, which does the work.
  }

  function retry() {
    const wait = backoff;
    backoff = Math.min(backoff * 2, BACKOFF_MAX_MS);
    setTimeout(connect, wait);
  }

  function onMessage(data) {
    if (typeof data !== 'string') return;
    let m;
    try { m = JSON.parse(data); } catch (e) { return; }
    if (!m || typeof m !== 'object') return;
    // Unknown types (and unknown fields) are ignored: newer daemons may send more.
    if (m.type === 'info') { hmi.info = m; renderInfo(m); }
    else if (m.type === 'settings') { hmi.settings = m; renderSettings(m); }
    else if (m.type === 'sample') onSample(m);
  }

  // First paint from the REST snapshot; the WebSocket wins if it was faster.
  async function firstPaint() {
    try {
      const res = await fetch('/api/state', { cache: 'no-store' });
      if (!res.ok) return;
      const st = await res.json();
      if (st.info && !hmi.info) { hmi.info = st.info; renderInfo(st.info); }
      if (st.settings && !hmi.settings) { hmi.settings = st.settings; renderSettings(st.settings); }
      if (st.sample && !hmi.sample) renderSample(st.sample);
    } catch (e) { /* no server (yet): the WebSocket loop reports it */ }
  }

  // Data is stale when not connected or when samples stopped coming (daemon stuck).
  function checkStale() {
    const periodMs = (hmi.sample && hmi.sample.period_ms) || (hmi.info && hmi.info.period_ms) || 150;
    const quiet = performance.now() - lastSampleAt > Math.max(2000, 10 * periodMs);
    const stale = !hmi.connected || (hmi.sample !== null && quiet);
    document.body.classList.toggle('stale', stale && hmi.sample !== null);
    $('stale').hidden = !(stale && hmi.sample !== null);
  }

  // ---------- actions ----------

  const ACTION_IDS = ['btn-reset', 'btn-stop', 'btn-reload', 'token'];

  function actionsEnabled() {
    // Until info says otherwise, allow: the server enforces it anyway.
    return !(hmi.info && hmi.info.actions_enabled === false);
  }

  function renderActionsEnabled() {
    const on = actionsEnabled();
    for (const id of ACTION_IDS) $(id).disabled = !on;
    const res = $('action-result');
    if (!on) {
      res.textContent = 'read-only: no token file configured';
      res.className = 'action-result ro';
    } else if (res.classList.contains('ro')) {
      res.textContent = '—';
      res.className = 'action-result';
    }
  }

  function showResult(text, ok) {
    $('action-result').textContent = text;
    $('action-result').className = `action-result ${ok ? 'ok' : 'err'}`;
  }

  async function act(action) {
    if (!actionsEnabled()) return;
    const token = $('token').value.trim();
    const headers = {};
    if (token) headers['X-Contourd-Token'] = token;
    showResult(`${action}: sending…`, true);
    let status = 0, ok = false, message = '';
    try {
      const res = await fetch(`/api/action/${action}`, {
        method: 'POST', headers, cache: 'no-store', credentials: 'same-origin',
      });
      status = res.status;
      const body = await res.text();
      try {
        const j = JSON.parse(body);
        ok = typeof j.ok === 'boolean' ? j.ok && res.ok : res.ok;
        message = typeof j.message === 'string' ? j.message : '';
      } catch (e) {
        ok = res.ok;
        message = body.trim().slice(0, 200);
      }
    } catch (e) {
      message = `no response (${e.message || e})`;
    }
    hmi.lastAction = { action, status, ok, message };
    hmi.actions += 1;
    if (ok) showResult(`${action}: accepted${message ? ` — ${message}` : ''}`, true);
    else if (status) showResult(`${action}: refused (${status})${message ? `: ${message}` : ''}`, false);
    else showResult(`${action}: failed: ${message}`, false);
  }

  function setupActions() {
    const input = $('token');
    try { input.value = sessionStorage.getItem(TOKEN_KEY) || ''; } catch (e) { /* storage off */ }
    input.addEventListener('input', () => {
      try {
        if (input.value) sessionStorage.setItem(TOKEN_KEY, input.value);
        else sessionStorage.removeItem(TOKEN_KEY);
      } catch (e) { /* storage off: the token lives in the field only */ }
    });
    // Stop is one click, no confirmation: it must be immediate.
    $('btn-stop').addEventListener('click', () => act('stop'));
    $('btn-reset').addEventListener('click', () => act('reset'));
    $('btn-reload').addEventListener('click', () => act('reload'));
  }

  // ---------- plots ----------

  const css = getComputedStyle(document.documentElement);
  const color = (name, fallback) => css.getPropertyValue(name).trim() || fallback;
  const C = {
    bg: color('--plot-bg', '#fff'), grid: color('--plot-grid', '#e3e7eb'),
    axis: color('--plot-axis', '#9aa3ad'), text: color('--plot-text', '#4a525c'),
    fault: color('--plot-fault', 'rgba(185,28,28,0.1)'), font: color('--font', 'sans-serif'),
    meas: color('--series-meas', '#1d5fbf'), set: color('--series-set', '#d9480f'),
    prio: color('--series-prio', '#7b3fb5'), speed: color('--series-speed', '#15803d'),
  };

  // minSpan keeps a flat signal from being blown up into noise by auto-scaling.
  const PLOTS = [
    { id: 'plot-dz', minSpan: 0.5, series: [
      { key: 'setpoint_dz_mm', color: C.set, dash: [6, 4] }, { key: 'dz_mm', color: C.meas }] },
    { id: 'plot-theta-x', minSpan: 0.5, series: [
      { key: 'setpoint_theta_x_deg', color: C.set, dash: [6, 4] }, { key: 'theta_x_deg', color: C.meas }] },
    { id: 'plot-theta-y', minSpan: 0.5, series: [
      { key: 'setpoint_theta_y_deg', color: C.set, dash: [6, 4] }, { key: 'theta_y_deg', color: C.meas }] },
    { id: 'plot-s', fixed: [0, 1], series: [{ key: 's', color: C.prio }] },
    { id: 'plot-speed', minSpan: 10, series: [
      { key: 'set_speed_mm_s', color: C.set, dash: [6, 4] }, { key: 'speed_mm_s', color: C.speed }] },
  ];

  function niceStep(span, n) {
    const raw = span / n;
    const mag = 10 ** Math.floor(Math.log10(raw));
    const f = raw / mag;
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
  }

  function yRange(p, list) {
    if (p.fixed) return { lo: p.fixed[0] - 0.04, hi: p.fixed[1] + 0.04, step: 0.25 };
    let lo = Infinity, hi = -Infinity;
    for (const s of list) {
      for (const ser of p.series) {
        const v = s[ser.key];
        if (isNum(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
      }
    }
    if (lo > hi) { lo = -p.minSpan / 2; hi = p.minSpan / 2; }
    if (hi - lo < p.minSpan) {
      const mid = (hi + lo) / 2;
      [lo, hi] = [mid - p.minSpan / 2, mid + p.minSpan / 2];
    }
    const m = (hi - lo) * 0.08; // a little air above and below the curves
    return { lo: lo - m, hi: hi + m, step: niceStep(hi - lo + 2 * m, 4) };
  }

  function drawPlot(p, list, x0, gapS) {
    const w = p.canvas.parentElement.clientWidth;
    const h = p.canvas.parentElement.clientHeight;
    if (w < 20 || h < 20) return;
    const dpr = window.devicePixelRatio || 1;
    const bw = Math.round(w * dpr), bh = Math.round(h * dpr);
    // Backing store in device pixels so lines stay sharp on HiDPI screens and after zooming.
    if (p.canvas.width !== bw || p.canvas.height !== bh) { p.canvas.width = bw; p.canvas.height = bh; }
    const ctx = p.ctx;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = C.bg;
    ctx.fillRect(0, 0, w, h);

    const L = 54, R = 10, T = 8, B = 20;
    const pw = w - L - R, ph = h - T - B;
    const { lo, hi, step } = yRange(p, list);
    const X = (t) => L + ((t - x0) / WINDOW_S) * pw;
    const Y = (v) => T + (1 - (v - lo) / (hi - lo)) * ph;

    ctx.font = `11px ${C.font}`;
    ctx.lineWidth = 1;

    // Fault periods shaded, so a latch is visible next to the signals that led to it.
    ctx.fillStyle = C.fault;
    let fStart = null;
    list.forEach((s, i) => {
      const inFault = s.state === 'fault';
      if (inFault && fStart === null) fStart = s.t_s;
      if (fStart !== null && (!inFault || i === list.length - 1)) {
        const a = Math.max(X(fStart), L);
        ctx.fillRect(a, T, Math.min(X(s.t_s), L + pw) - a, ph);
        fStart = null;
      }
    });

    // Horizontal grid and y tick labels.
    ctx.fillStyle = C.text;
    ctx.strokeStyle = C.grid;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    let decimals = 0; // enough digits for the step (0.25 needs 2, 0.2 needs 1)
    while (decimals < 6 && Math.abs(step * 10 ** decimals - Math.round(step * 10 ** decimals)) > 1e-6) decimals += 1;
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-12; v += step) {
      const y = Math.round(Y(v)) + 0.5;
      ctx.beginPath(); ctx.moveTo(L, y); ctx.lineTo(L + pw, y); ctx.stroke();
      const label = Math.abs(v) < step / 1e6 ? 0 : v;
      ctx.fillText(label.toFixed(decimals), L - 6, y);
    }
    // Vertical grid every 5 s of run time; labels scroll with the data.
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (let t = Math.ceil(x0 / 5) * 5; t <= x0 + WINDOW_S + 1e-9; t += 5) {
      const x = Math.round(X(t)) + 0.5;
      ctx.beginPath(); ctx.moveTo(x, T); ctx.lineTo(x, T + ph); ctx.stroke();
      if (t >= 0 && x > L + 12 && x < L + pw - 8) ctx.fillText(String(t), x, T + ph + 4);
    }
    ctx.strokeStyle = C.axis;
    ctx.strokeRect(L + 0.5, T + 0.5, pw - 1, ph - 1);

    // Series, clipped to the plot area; a gap in time (or a missing value) lifts the pen.
    ctx.save();
    ctx.beginPath();
    ctx.rect(L, T, pw, ph);
    ctx.clip();
    ctx.lineWidth = 1.75;
    ctx.lineJoin = 'round';
    for (const ser of p.series) {
      ctx.strokeStyle = ser.color;
      ctx.setLineDash(ser.dash || []);
      ctx.beginPath();
      let prevT = null;
      for (const s of list) {
        const v = s[ser.key];
        if (!isNum(v)) { prevT = null; continue; }
        if (prevT === null || s.t_s - prevT > gapS) ctx.moveTo(X(s.t_s), Y(v));
        else ctx.lineTo(X(s.t_s), Y(v));
        prevT = s.t_s;
      }
      ctx.stroke();
    }
    ctx.restore();
  }

  let drawPending = false;

  // Samples come up to 20/s; coalesce into one redraw per animation frame.
  function scheduleDraw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(drawAll);
  }

  function drawAll() {
    drawPending = false;
    const list = hmi.samples;
    const tEnd = list.length ? list[list.length - 1].t_s : WINDOW_S;
    const x0 = tEnd - WINDOW_S;
    const periodMs = (hmi.sample && hmi.sample.period_ms) || (hmi.info && hmi.info.period_ms) || 150;
    const gapS = Math.max(1, (4 * periodMs) / 1000);
    for (const p of PLOTS) drawPlot(p, list, x0, gapS);
    hmi.redraws += 1;
  }

  function setupPlots() {
    for (const p of PLOTS) {
      p.canvas = $(p.id);
      p.ctx = p.canvas.getContext('2d');
    }
    // Size changes (window resize, zoom, devicePixelRatio) re-render at the new resolution.
    // (A devicePixelRatio change alone is picked up by drawPlot on the next sample.)
    const ro = new ResizeObserver(scheduleDraw);
    for (const p of PLOTS) ro.observe(p.canvas.parentElement);
    scheduleDraw();
  }

  // ---------- start ----------

  function start() {
    setupActions();
    setupPlots();
    setConnected(false);
    firstPaint();
    connect();
    setInterval(checkStale, 500);
  }

  start(); // the script is loaded with defer: the DOM is complete here
})();

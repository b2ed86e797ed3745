/* Replay page (offboard.viewer, docs/VIEWER.md): a 3D scene and linked time panels, built with
   plotly.js from the JSON payload in #replay-data. A file replay draws once; the daemon's live view
   (meta.live) appends samples arriving as server-sent events on /events. */
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("replay-data").textContent);
  const M = D.meta, S = D.series, KEYS = Object.keys(S);
  for (const k of KEYS) {            // delta-encoded series (payload.py _delta): integers at a quantum
    const e = S[k];
    if (e && e.d) { let acc = 0; S[k] = e.d.map((v) => { acc += v; return acc * e.q; }); }
  }
  const $ = (id) => document.getElementById(id);
  const g3 = $("scene3d"), g2 = $("panels"), slider = $("slider");
  const PALETTE = ["#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948", "#b07aa1",
                   "#ff9da7", "#9c755f", "#bab0ac"];
  const MAX_LIVE = 20000;
  const st = { idx: 0, colour: "speed", follow: true, playing: false, tPlay: 0, lastTs: 0,
               pending: false, redrawDue: false, revision: 0, lastCursor: 0 };
  const TR = {};
  window.addEventListener("error", (e) => { $("errors").textContent += "error: " + e.message + "\n"; });

  const n = () => S.t.length;
  const finite = (v) => typeof v === "number" && isFinite(v);
  const maxOf = (a) => { let m = -Infinity; for (const v of a) if (finite(v) && v > m) m = v; return m; };
  const minOf = (a) => { let m = Infinity; for (const v of a) if (finite(v) && v < m) m = v; return m; };
  const fmt = (v, d) => (finite(v) ? v.toFixed(d) : "-");
  function argmin(a) { let k = -1, m = Infinity; a.forEach((v, i) => { if (finite(v) && v < m) { m = v; k = i; } }); return k; }
  function nearest(t) {           // index of the sample nearest to time t (S.t ascending)
    let lo = 0, hi = n() - 1;
    if (hi < 0) return 0;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (S.t[mid] < t) lo = mid; else hi = mid; }
    return Math.abs(S.t[hi] - t) < Math.abs(S.t[lo] - t) ? hi : lo;
  }

  // -- 3D scene -------------------------------------------------------------------------------
  function meshTraces() {
    return D.obstacles.map((g) => {
      const inst = g.x.length / g.stride, I = [], J = [], K = [];
      for (let m = 0; m < inst; m++) {
        const off = m * g.stride;
        for (let f = 0; f < g.faces.length; f += 3) {
          I.push(g.faces[f] + off); J.push(g.faces[f + 1] + off); K.push(g.faces[f + 2] + off);
        }
      }
      return { type: "mesh3d", name: g.label, x: g.x, y: g.y, z: g.z, i: I, j: J, k: K,
               color: g.color, opacity: g.opacity, flatshading: true, showlegend: true,
               hoverinfo: "name", lighting: { ambient: 0.55, diffuse: 0.8, specular: 0.05 } };
    });
  }
  function colourSpec() {
    if (st.colour === "clearance" && S.clearance) {
      const hi = Math.max(0.1, Math.min(3, maxOf(S.clearance)));
      return { color: S.clearance, cmin: 0, cmax: hi, title: "clearance, m",
               colorscale: [[0, "#b2182b"], [0.3, "#f4a582"], [0.6, "#fddc5c"], [1, "#1a9850"]] };
    }
    const hi = maxOf(S.speed);
    return { color: S.speed, cmin: 0, cmax: finite(hi) && hi > 0 ? hi : 1, title: "speed, m/s",
             colorscale: "Viridis" };
  }
  function pointTrace(name, p, color, symbol, size) {
    const ok = p && p.length === 3 && p.every(finite);
    return { type: "scatter3d", mode: "markers", name: name, x: ok ? [p[0]] : [], y: ok ? [p[1]] : [],
             z: ok ? [p[2]] : [], marker: { color: color, symbol: symbol, size: size, line: { color: "#000", width: 1 } },
             hovertemplate: name + "<br>%{x:.2f}, %{y:.2f}, %{z:.2f}<extra></extra>" };
  }
  const at = (i) => (i >= 0 && i < n() ? [S.x[i], S.y[i], S.z[i]] : null);
  function cursorGeometry(i) {
    const p = at(i);
    if (!p) return { p: null, x: [], y: [], z: [] };
    const L = M.arrow_len, f = [S.fx[i] || 0, S.fy[i] || 0, S.fz[i] || 0];
    return { p: p, x: [p[0], p[0] + L * f[0]], y: [p[1], p[1] + L * f[1]], z: [p[2], p[2] + L * f[2]] };
  }
  function box() {
    const lo = M.box[0].slice(), hi = M.box[1].slice();
    [S.x, S.y, S.z].forEach((a, k) => {
      if (!a.length) return;
      const m0 = minOf(a), m1 = maxOf(a), pad = 1.0;
      if (m0 - pad < lo[k]) lo[k] = m0 - pad;
      if (m1 + pad > hi[k]) hi[k] = m1 + pad;
    });
    return [lo, hi];
  }
  function traces3d() {
    const out = meshTraces(), c = colourSpec();
    TR.path = out.length;
    out.push({ type: "scatter3d", mode: "lines", name: "trajectory", x: S.x, y: S.y, z: S.z, customdata: S.t,
               line: { width: 6, color: c.color, colorscale: c.colorscale, cmin: c.cmin, cmax: c.cmax, showscale: true,
                       colorbar: { title: { text: c.title }, len: 0.5, x: 1.0, thickness: 14 } },
               hovertemplate: "t %{customdata:.2f} s<br>%{x:.2f}, %{y:.2f}, %{z:.2f}<extra>trajectory</extra>" });
    (M.routes || []).forEach((r, k) => {
      out.push({ type: "scatter3d", mode: "lines+markers", name: r.name, x: r.points.map((q) => q[0]),
                 y: r.points.map((q) => q[1]), z: r.points.map((q) => q[2]),
                 line: { width: 3, color: k ? "#9467bd" : "#17becf", dash: "dash" }, marker: { size: 3 },
                 hovertemplate: r.name + "<br>%{x:.2f}, %{y:.2f}, %{z:.2f}<extra></extra>" });
    });
    (M.stalls || []).forEach((q, k) => out.push(pointTrace("stall " + (k + 1), q, "#e377c2", "x", 8)));
    if (S.gx) {
      TR.subgoal = out.length;
      out.push(pointTrace("the law's goal (subgoal)", null, "#17becf", "circle-open", 6));
    }
    if (D.sensed && D.sensed.t.length) {       // what the sensors built (fly --sense): the update at the cursor
      TR.sensedVox = out.length;
      out.push({ type: "scatter3d", mode: "markers", name: "sensed voxels", x: [], y: [], z: [],
                 marker: { size: 2, color: "#8c564b", opacity: 0.6 }, hoverinfo: "name" });
      TR.sensedBox = out.length;
      out.push({ type: "scatter3d", mode: "lines", name: "sensed map (what the law flew on)", x: [], y: [], z: [],
                 line: { width: 2, color: "#d62728" }, hoverinfo: "name" });
    }
    TR.start = out.length; out.push(pointTrace("start", M.start, "#111111", "square", 5));
    TR.goal = out.length; out.push(pointTrace("goal", M.goal, "#d62728", "diamond", 7));
    const ir = M.t_reached != null && n() ? nearest(M.t_reached) : -1;
    TR.reached = out.length; out.push(pointTrace("goal reached", at(ir), "#2ca02c", "circle", 6));
    const ic = S.clearance ? argmin(S.clearance) : -1;
    TR.minc = out.length;
    out.push(pointTrace(ic >= 0 ? "least clearance " + fmt(S.clearance[ic], 2) + " m" : "least clearance",
                        at(ic), "#ff7f0e", "x", 5));
    const cg = cursorGeometry(st.idx);
    TR.vehicle = out.length;
    out.push({ type: "scatter3d", mode: "markers", name: "vehicle", x: cg.p ? [cg.p[0]] : [],
               y: cg.p ? [cg.p[1]] : [], z: cg.p ? [cg.p[2]] : [],
               marker: { size: 9, color: "#e31a1c", line: { color: "#000", width: 1 } }, hoverinfo: "name" });
    TR.arrow = out.length;
    out.push({ type: "scatter3d", mode: "lines+markers", name: "thrust direction", x: cg.x, y: cg.y, z: cg.z,
               line: { width: 7, color: "#ff7f0e" }, marker: { size: [1, 5], color: "#ff7f0e", symbol: "diamond" },
               hoverinfo: "name" });
    return out;
  }
  function layout3d() {
    const [lo, hi] = box(), ext = [0, 1, 2].map((k) => Math.max(1e-3, hi[k] - lo[k])), big = Math.max(...ext);
    const axis = (k) => ({ title: { text: M.axes[k] }, range: (M.frame === "NED" && k === 2) ? [hi[k], lo[k]] : [lo[k], hi[k]],
                           backgroundcolor: "#f7f7f7", showbackground: true });
    return { margin: { l: 0, r: 0, t: 0, b: 0 }, uirevision: "keep", datarevision: st.revision,
             legend: { x: 0, y: 1, bgcolor: "rgba(255,255,255,0.75)", font: { size: 11 } },
             scene: { xaxis: axis(0), yaxis: axis(1), zaxis: axis(2), aspectmode: "manual",
                      aspectratio: { x: ext[0] / big, y: ext[1] / big, z: ext[2] / big },
                      camera: { eye: { x: -0.75, y: -1.15, z: 0.95 } } } };
  }

  // -- linked panels ----------------------------------------------------------------------------
  const yname = (k) => (k === 0 ? "y" : "y" + (k + 1));
  const yaxisKey = (k) => (k === 0 ? "yaxis" : "yaxis" + (k + 1));
  const legendKey = (k) => (k === 0 ? "legend" : "legend" + (k + 1));
  function domains() {
    const P = D.panels, w = P.map((p) => (p.kind === "bands" ? 0.45 : 1)), gap = 0.045;
    const tot = w.reduce((a, b) => a + b, 0), usable = 1 - gap * (P.length - 1);
    let top = 1;
    return w.map((wi) => { const h = usable * wi / tot, d = [Math.max(0, top - h), top]; top -= h + gap; return d; });
  }
  function panelTraces() {
    const out = [];
    D.panels.forEach((p, k) => {
      (p.traces || []).forEach((tr, j) => {
        if (!S[tr.key]) return;
        out.push({ type: "scatter", mode: "lines", name: tr.name, x: S.t, y: S[tr.key], xaxis: "x", yaxis: yname(k),
                   legend: legendKey(k), line: { width: 1.4, color: PALETTE[j % PALETTE.length] },
                   hovertemplate: tr.name + " %{y:.4g} at t %{x:.2f} s<extra></extra>" });
      });
    });
    return out;
  }
  function tEnd() { return n() ? S.t[n() - 1] : 1; }
  function bandShapes(k, ann) {
    const rows = ["mode", "phase"].filter((c) => D.runs[c]);
    const shapes = [];
    const t0 = n() ? S.t[0] : 0, t1 = tEnd(), span = Math.max(1e-9, t1 - t0);
    rows.forEach((c, r) => {
      const R = D.runs[c] || [];
      R.forEach((run, j) => {
        const xa = Math.max(run[0], t0), xb = j + 1 < R.length ? R[j + 1][0] : t1;
        if (xb <= xa) return;
        shapes.push({ type: "rect", xref: "x", yref: yname(k), x0: xa, x1: xb, y0: r + 0.06, y1: r + 0.94,
                      fillcolor: PALETTE[(run[1] + (c === "mode" ? 5 : 0)) % PALETTE.length], opacity: 0.75,
                      line: { width: 0 }, layer: "below" });
        if ((xb - xa) / span > 0.05) {
          ann.push({ x: (xa + xb) / 2, y: r + 0.5, xref: "x", yref: yname(k), showarrow: false,
                     text: D.cats[c][run[1]], font: { size: 10, color: "#111" } });
        }
      });
    });
    return { shapes: shapes, rows: rows };
  }
  function panelLayout() {
    const dom = domains(), L = { margin: { l: 60, r: 10, t: 26, b: 40 }, height: Math.max(320, 150 * D.panels.length),
      showlegend: true, hovermode: "x", uirevision: "keep", datarevision: st.revision,
      xaxis: { domain: [0, 0.84], anchor: yname(D.panels.length - 1), title: { text: "t, s" },
               range: [n() ? S.t[0] : 0, tEnd()] },
      shapes: [{ type: "line", xref: "x", yref: "paper", x0: 0, x1: 0, y0: 0, y1: 1, line: { color: "#e31a1c", width: 1.5 } }],
      annotations: [] };
    const ct = n() ? S.t[Math.min(st.idx, n() - 1)] : 0;
    L.shapes[0].x0 = L.shapes[0].x1 = ct;
    D.panels.forEach((p, k) => {
      const ax = { domain: dom[k], anchor: "x", title: { text: p.unit, font: { size: 11 } }, zeroline: false };
      if (p.log) ax.type = "log";
      L.annotations.push({ text: "<b>" + p.title + "</b>", xref: "paper", yref: "paper", x: 0, y: dom[k][1],
                           xanchor: "left", yanchor: "bottom", showarrow: false, font: { size: 11 } });
      L[legendKey(k)] = { x: 0.855, y: dom[k][1], yanchor: "top", xanchor: "left", font: { size: 10 } };
      if (p.kind === "bands") {
        const b = bandShapes(k, L.annotations);
        L.shapes.push(...b.shapes);
        ax.range = [0, b.rows.length]; ax.tickvals = b.rows.map((_, r) => r + 0.5); ax.ticktext = b.rows;
        ax.showgrid = false; ax.fixedrange = true; ax.title = { text: "" };
      }
      if (p.hline != null) {
        L.shapes.push({ type: "line", xref: "x domain", yref: yname(k), x0: 0, x1: 1, y0: p.hline, y1: p.hline,
                        line: { color: "#777", dash: "dot", width: 1 } });
        L.annotations.push({ text: p.hline_name + " " + p.hline + " m", xref: "x domain", yref: yname(k), x: 1,
                             y: p.hline, xanchor: "right", yanchor: "bottom", showarrow: false, font: { size: 9, color: "#555" } });
      }
      L[yaxisKey(k)] = ax;
    });
    if (M.t_reached != null) {
      L.shapes.push({ type: "line", xref: "x", yref: "paper", x0: M.t_reached, x1: M.t_reached, y0: 0, y1: 1,
                      line: { color: "#2ca02c", width: 1.5, dash: "dash" } });
      L.annotations.push({ text: "goal reached " + fmt(M.t_reached, 1) + " s", xref: "x", yref: "paper", x: M.t_reached,
                           y: 1, xanchor: "right", yanchor: "top", showarrow: false, font: { size: 10, color: "#2ca02c" } });
    }
    return L;
  }

  // -- cursor (slider) ----------------------------------------------------------------------------
  function readout() {
    const i = st.idx;
    if (!n()) { $("readout").textContent = M.live ? "waiting for the first sample ..." : "no samples"; return; }
    const run = (c) => { const R = D.runs[c]; if (!R || !R.length) return null;
      let name = null; for (const r of R) { if (r[0] <= S.t[i] + 1e-9) name = D.cats[c][r[1]]; else break; } return name; };
    const parts = ["t " + fmt(S.t[i], 2) + " s"];
    ["phase", "mode"].forEach((c) => { const v = run(c); if (v) parts.push(c + " " + v); });
    parts.push("p " + [S.x[i], S.y[i], S.z[i]].map((v) => fmt(v, 2)).join(" ") + " m");
    parts.push("speed " + fmt(S.speed[i], 2) + " m/s");
    if (S.dist) parts.push("to goal " + fmt(S.dist[i], 2) + " m");
    if (S.clearance) parts.push("clearance " + fmt(S.clearance[i], 2) + " m");
    ["V1", "V2"].forEach((k) => { if (S[k]) parts.push(k + " " + (finite(S[k][i]) ? S[k][i].toPrecision(4) : "-")); });
    if (S.thrust_sp) parts.push("thrust " + fmt(S.thrust_sp[i], 3));
    else if (S.u) parts.push("u " + (finite(S.u[i]) ? S.u[i].toPrecision(3) : "-") + " N");
    $("readout").textContent = parts.join("   ");
  }
  function drawCursor() {
    st.pending = false;
    const cg = cursorGeometry(st.idx);
    const p = cg.p || [null, null, null];
    Plotly.restyle(g3, { x: [cg.p ? [p[0]] : [], cg.x], y: [cg.p ? [p[1]] : [], cg.y], z: [cg.p ? [p[2]] : [], cg.z] },
                   [TR.vehicle, TR.arrow]);
    if (TR.subgoal !== undefined) {
      const g = [S.gx[st.idx], S.gy[st.idx], S.gz[st.idx]], ok = g.every(finite);
      Plotly.restyle(g3, { x: [ok ? [g[0]] : []], y: [ok ? [g[1]] : []], z: [ok ? [g[2]] : []] }, [TR.subgoal]);
    }
    const t = n() ? S.t[st.idx] : 0;
    if (TR.sensedVox !== undefined) {
      const ts = D.sensed.t;
      let u = 0;
      while (u + 1 < ts.length && ts[u + 1] <= t) u++;
      const v = D.sensed.voxels[u], b = D.sensed.boxes[u];
      Plotly.restyle(g3, { x: [v[0], b[0]], y: [v[1], b[1]], z: [v[2], b[2]] }, [TR.sensedVox, TR.sensedBox]);
    }
    Plotly.relayout(g2, { "shapes[0].x0": t, "shapes[0].x1": t });
    readout();
  }
  function setIndex(i, fromUser) {
    st.idx = Math.max(0, Math.min(n() - 1, i | 0));
    slider.value = String(st.idx);
    if (fromUser && M.live) { st.follow = st.idx >= n() - 1; $("follow").checked = st.follow; }
    if (!st.pending) { st.pending = true; requestAnimationFrame(drawCursor); }
  }

  // -- playback, toggles --------------------------------------------------------------------------
  function tick(ts) {
    if (!st.playing) return;
    const dt = st.lastTs ? (ts - st.lastTs) / 1000 : 0;
    st.lastTs = ts;
    st.tPlay += dt * Number($("speedup").value);
    if (st.tPlay >= tEnd()) { st.tPlay = tEnd(); stop(); }
    if (ts - st.lastCursor > 50 || !st.playing) { st.lastCursor = ts; setIndex(nearest(st.tPlay)); }
    if (st.playing) requestAnimationFrame(tick);
  }
  function stop() { st.playing = false; $("play").textContent = "play"; }
  $("play").addEventListener("click", () => {
    if (st.playing) { stop(); return; }
    if (!n()) return;
    st.playing = true; st.lastTs = 0; $("play").textContent = "pause";
    st.tPlay = st.idx >= n() - 1 ? S.t[0] : S.t[st.idx];
    if (M.live) { st.follow = false; $("follow").checked = false; }
    requestAnimationFrame(tick);
  });
  slider.addEventListener("input", () => setIndex(Number(slider.value), true));
  document.querySelectorAll("input[name=colour]").forEach((r) => r.addEventListener("change", () => {
    st.colour = r.value;
    const c = colourSpec();
    Plotly.restyle(g3, { "line.color": [c.color], "line.cmin": c.cmin, "line.cmax": c.cmax,
                         "line.colorscale": [c.colorscale], "line.colorbar.title.text": c.title }, [TR.path]);
  }));
  if (!S.clearance) document.querySelector("input[value=clearance]").disabled = true;

  // -- live samples -------------------------------------------------------------------------------
  function pushRun(c, t, name) {
    if (!D.cats[c]) { D.cats[c] = []; D.runs[c] = []; }
    let code = D.cats[c].indexOf(name);
    if (code < 0) { D.cats[c].push(name); code = D.cats[c].length - 1; }
    const R = D.runs[c];
    if (!R.length || R[R.length - 1][1] !== code) R.push([t, code]);
  }
  function ingest(rows) {
    for (const r of rows) {
      for (const k of KEYS) S[k].push(r[k] === undefined ? null : r[k]);
      ["phase", "mode"].forEach((c) => { if (typeof r[c] === "string") pushRun(c, r.t, r[c]); });
      if (r.goal !== undefined) M.goal = r.goal;
    }
    const extra = n() - MAX_LIVE;
    if (extra > 0) for (const k of KEYS) S[k].splice(0, extra);
  }
  function redrawAll() {
    st.redrawDue = false;
    st.revision += 1;
    if (st.follow) st.idx = Math.max(0, n() - 1);
    slider.max = String(Math.max(0, n() - 1));
    slider.value = String(st.idx);
    return Promise.all([Plotly.react(g3, traces3d(), layout3d()), Plotly.react(g2, panelTraces(), panelLayout())])
      .then(readout);
  }
  function startLive() {
    $("followbox").hidden = false;
    $("follow").addEventListener("change", () => { st.follow = $("follow").checked; if (st.follow) redrawAll(); });
    const es = new EventSource("events");
    es.addEventListener("samples", (ev) => {
      ingest(JSON.parse(ev.data));
      if (!st.redrawDue) { st.redrawDue = true; setTimeout(redrawAll, 250); }
    });
    es.addEventListener("open", () => { $("notes").textContent = "live: connected"; });
    es.addEventListener("error", () => { $("notes").textContent = "live: disconnected, retrying ..."; });
  }

  // -- start --------------------------------------------------------------------------------------
  $("subtitle").textContent = M.subtitle;
  if (M.notes && M.notes.length) $("notes").textContent = "notes: " + M.notes.join("; ");
  const cfg = { responsive: true, displaylogo: false };
  slider.max = String(Math.max(0, n() - 1));
  Promise.all([Plotly.newPlot(g3, traces3d(), layout3d(), cfg), Plotly.newPlot(g2, panelTraces(), panelLayout(), cfg)])
    .then(() => {
      g2.on("plotly_click", (ev) => { if (ev.points && ev.points.length) setIndex(nearest(ev.points[0].x), true); });
      g3.on("plotly_click", (ev) => {
        const pt = ev.points && ev.points[0];
        if (pt && pt.curveNumber === TR.path) setIndex(pt.pointNumber, true);
      });
      readout();
      if (M.live) startLive();
      document.body.dataset.ready = "1";
    });
  window.replay = { meta: M, series: S, traces: TR, setIndex: setIndex,
                    marker: () => { const d = g3.data[TR.vehicle]; return d.x.length ? [d.x[0], d.y[0], d.z[0]] : null; } };
})();

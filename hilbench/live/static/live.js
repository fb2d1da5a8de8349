// hilbench live console: the page. Data from /api/stream (server-sent events, five updates a
// second), actions to /api/action and /api/control. Every text from the server is set with
// textContent (never parsed as HTML): a test case's names and details are untrusted.
"use strict";
(function () {
  const token = new URLSearchParams(location.search).get("token") || "";
  const query = token ? "?token=" + encodeURIComponent(token) : "";
  const RAD = 180 / Math.PI;
  const DEG = (v) => ((((v * RAD) + 180) % 360) + 360) % 360 - 180; // rad -> deg in [-180, 180)
  const MAX_POINTS = 20000; // per series; beyond, every other point is dropped
  const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
    "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"];
  const live = { info: null, plots: {}, cols: {}, t: [], rows: 0, events: [], ended: false,
    manualNames: new Set(["operator_end"]), last: {} };
  window.hilbenchLive = live; // for tests and the screenshot script

  function $(id) { return document.getElementById(id); }
  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = String(text);
    return e;
  }
  function fmt(v, digits) {
    return (v === null || v === undefined || Number.isNaN(v)) ? "-" : Number(v).toFixed(digits);
  }
  function note(text, bad) {
    const n = $("action-result");
    n.textContent = text;
    n.className = bad ? "note err" : "note";
  }

  async function post(path, body) {
    const r = await fetch(path + query, {
      method: "POST",
      headers: { "Content-Type": "application/json", "X-Hilbench": "1",
        "X-Hilbench-Token": token },
      body: JSON.stringify(body),
    });
    let data = {};
    try { data = await r.json(); } catch (e) { data = { error: "no answer" }; }
    if (!r.ok) throw new Error(data.error || ("HTTP " + r.status));
    return data.ok || "";
  }

  // -- plots ---------------------------------------------------------------------------------
  function plotSpecs(info) {
    const thr = info.thrusters;
    return {
      position: [["truth.north", "north"], ["cmd.setpoint.north", "north setpoint"],
        ["truth.east", "east"], ["cmd.setpoint.east", "east setpoint"]],
      depth: [["truth.down", "depth"], ["cmd.setpoint.depth", "depth setpoint"]],
      heading: [["truth.heading", "heading", DEG], ["cmd.setpoint.heading", "setpoint", DEG]],
      commands: thr.map((id) => ["cmd.thruster." + id, "T" + id]),
      thrust: thr.map((id) => ["thruster." + id + ".thrust", "T" + id]),
      power: [["power.total", "total"], ["power.limit", "limit"]],
    };
  }

  // the event timeline on every time plot: a dashed line at each event (the operator's purple)
  function drawEventMarks(u) {
    const ctx = u.ctx, top = u.bbox.top, bottom = u.bbox.top + u.bbox.height;
    ctx.save();
    ctx.lineWidth = 1;
    ctx.setLineDash([3, 3]);
    for (const ev of live.events) {
      const x = u.valToPos(ev.t, "x", true);
      if (!(x >= u.bbox.left && x <= u.bbox.left + u.bbox.width)) continue;
      ctx.strokeStyle = isManual(ev.name) ? "#7b2cbf" : "#8899aa";
      ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, bottom); ctx.stroke();
    }
    ctx.restore();
  }

  function isManual(name) {
    return live.manualNames.has(name) || live.manualNames.has(name.replace(/_\d+$/, ""));
  }

  function makePlots(info) {
    const specs = plotSpecs(info);
    for (const [name, series] of Object.entries(specs)) {
      const box = $("plot-" + name);
      const opts = {
        width: Math.max(300, box.clientWidth || 440),
        height: 190,
        scales: { x: { time: false } },
        axes: [{ label: "t (s)", size: 36 }, { size: 56 }],
        series: [{ label: "t" }].concat(series.map((s, i) => ({
          label: s[1], stroke: COLORS[i % COLORS.length], width: 1.5,
          dash: s[1].includes("setpoint") ? [6, 4] : undefined,
          value: (u, v) => fmt(v, 2),
        }))),
        legend: { live: true },
        hooks: { draw: [drawEventMarks] },
      };
      const data = [live.t].concat(series.map(() => []));
      live.plots[name] = { series, data, u: new uPlot(opts, data, box) };
    }
    window.addEventListener("resize", () => {
      for (const [name, p] of Object.entries(live.plots)) {
        p.u.setSize({ width: Math.max(300, $("plot-" + name).clientWidth), height: 190 });
      }
      drawTrack();
    });
  }

  function append(series) {
    const t = series.t || [];
    if (!t.length) return;
    for (const [col, values] of Object.entries(series)) {
      if (col === "t") continue;
      const arr = live.cols[col] || (live.cols[col] = new Array(live.t.length).fill(null));
      for (const v of values) arr.push(v);
    }
    for (const v of t) live.t.push(v);
    for (const arr of Object.values(live.cols)) {
      while (arr.length < live.t.length) arr.push(null); // a column the rows did not have
    }
    if (live.t.length > MAX_POINTS) {
      const thin = (a) => a.filter((_, i) => i % 2 === 0);
      live.t = thin(live.t);
      for (const col of Object.keys(live.cols)) live.cols[col] = thin(live.cols[col]);
    }
    live.rows = live.t.length;
    document.body.dataset.rows = String(live.rows);
  }

  function redrawPlots() {
    for (const p of Object.values(live.plots)) {
      const data = [live.t.slice()];
      for (const [col, , scale] of p.series) {
        const src = live.cols[col] || [];
        data.push(scale ? src.map((v) => (v === null ? null : scale(v))) : src.slice());
      }
      p.data = data;
      p.u.setData(data);
    }
  }

  // -- the north-east track ------------------------------------------------------------------
  let pathPoints = null;
  function drawTrack() {
    const c = $("track");
    const ctx = c.getContext("2d");
    const W = c.width, H = c.height, pad = 34;
    ctx.clearRect(0, 0, W, H);
    const N = live.cols["truth.north"] || [], E = live.cols["truth.east"] || [];
    const eN = live.cols["cs.estimate.north"] || [], eE = live.cols["cs.estimate.east"] || [];
    const sN = live.cols["cmd.setpoint.north"] || [], sE = live.cols["cmd.setpoint.east"] || [];
    const pts = [];
    const keep = (n, e) => { if (n !== null && e !== null && isFinite(n) && isFinite(e)) pts.push([n, e]); };
    for (let i = 0; i < N.length; i++) keep(N[i], E[i]);
    const spN = sN.length ? sN[sN.length - 1] : null, spE = sE.length ? sE[sE.length - 1] : null;
    keep(spN, spE);
    if (pathPoints) for (const p of pathPoints) keep(p[0], p[1]);
    if (!pts.length) return;
    let n0 = Math.min(...pts.map((p) => p[0])), n1 = Math.max(...pts.map((p) => p[0]));
    let e0 = Math.min(...pts.map((p) => p[1])), e1 = Math.max(...pts.map((p) => p[1]));
    const span = Math.max(n1 - n0, e1 - e0, 2) * 1.15; // m, the same scale both ways
    const nc = (n0 + n1) / 2, ec = (e0 + e1) / 2;
    const s = Math.min(W - 2 * pad, H - 2 * pad) / span;
    const x = (e) => W / 2 + (e - ec) * s, y = (n) => H / 2 - (n - nc) * s;
    // grid
    const step = Math.pow(10, Math.floor(Math.log10(span / 2)));
    ctx.strokeStyle = "#e5e9ee"; ctx.fillStyle = "#6c7a89"; ctx.font = "11px sans-serif";
    ctx.lineWidth = 1;
    for (let g = Math.ceil((ec - span / 2) / step) * step; g <= ec + span / 2; g += step) {
      ctx.beginPath(); ctx.moveTo(x(g), pad / 2); ctx.lineTo(x(g), H - pad); ctx.stroke();
      ctx.fillText(g.toFixed(step < 1 ? 1 : 0), x(g) - 8, H - pad + 14);
    }
    for (let g = Math.ceil((nc - span / 2) / step) * step; g <= nc + span / 2; g += step) {
      ctx.beginPath(); ctx.moveTo(pad, y(g)); ctx.lineTo(W - pad / 2, y(g)); ctx.stroke();
      ctx.fillText(g.toFixed(step < 1 ? 1 : 0), 2, y(g) + 4);
    }
    ctx.fillText("east (m) →", W - 80, H - 4);
    ctx.fillText("north (m) ↑", 4, 12);
    const line = (ns, es, color, width, dash) => {
      ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash(dash || []);
      ctx.beginPath();
      let on = false;
      for (let i = 0; i < ns.length; i++) {
        if (ns[i] === null || es[i] === null) { on = false; continue; }
        if (on) ctx.lineTo(x(es[i]), y(ns[i])); else ctx.moveTo(x(es[i]), y(ns[i]));
        on = true;
      }
      ctx.stroke(); ctx.setLineDash([]);
    };
    if (pathPoints) line(pathPoints.map((p) => p[0]), pathPoints.map((p) => p[1]), "#999", 2, [5, 4]);
    line(eN, eE, "#ff7f0e", 1);
    line(N, E, "#1f77b4", 2);
    if (spN !== null && spE !== null) {
      ctx.strokeStyle = "#d62728"; ctx.lineWidth = 2;
      const X = x(spE), Y = y(spN);
      ctx.beginPath(); ctx.moveTo(X - 7, Y); ctx.lineTo(X + 7, Y); ctx.moveTo(X, Y - 7);
      ctx.lineTo(X, Y + 7); ctx.stroke();
    }
    const last = N.length - 1;
    const hd = live.cols["truth.heading"] || [];
    if (last >= 0 && N[last] !== null) {
      const X = x(E[last]), Y = y(N[last]), h = hd[last] || 0;
      ctx.fillStyle = "#1f77b4";
      ctx.beginPath(); ctx.arc(X, Y, 5, 0, 2 * Math.PI); ctx.fill();
      ctx.strokeStyle = "#1f77b4"; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(X, Y);
      ctx.lineTo(X + 16 * Math.sin(h), Y - 16 * Math.cos(h)); ctx.stroke();
    }
  }

  // -- state panels ----------------------------------------------------------------------------
  function chips(box, items) {
    box.replaceChildren(...items.map(([label, ok, title]) => {
      const c = el("span", ok ? "chip" : "chip bad", label);
      c.title = title;
      return c;
    }));
  }

  function showState(msg) {
    const st = msg.status;
    $("t").textContent = fmt(st.t, 1);
    $("pace").textContent = st.pace;
    $("mode").textContent = msg.mode || "-";
    chips($("sensors"), Object.entries(msg.valid).map(([s, ok]) =>
      [s, ok, ok ? s + ": valid" : s + ": not valid"]));
    const failed = live.info.thrusters.map((id) => {
      const col = live.cols["thruster." + id + ".failed"] || [];
      const bad = col.length && col[col.length - 1] === 1;
      return ["T" + id, !bad, bad ? "failed" : "working"];
    });
    chips($("thrusters"), failed);
    const alarms = Object.entries(msg.alarms).sort((a, b) => (b[1] - a[1]) || a[0].localeCompare(b[0]));
    $("alarms").replaceChildren(...alarms.map(([name, on]) =>
      el("li", on ? "on" : "off", name + (on ? "  ACTIVE" : ""))));
    const body = $("criteria").tBodies[0];
    body.replaceChildren(...(msg.criteria || []).map((c) => {
      const tr = el("tr");
      tr.append(el("td", "", c.name), el("td", c.verdict, c.verdict));
      const value = c.measured === undefined ? (c.detail || "") :
        fmt(c.measured, 3) + " " + (c.sense || "") + " " + (c.limit === null ? "" : c.limit) + " " + (c.unit || "");
      tr.append(el("td", "", value));
      return tr;
    }));
    for (const ev of msg.events) {
      live.events.push(ev);
      const li = el("li", isManual(ev.name) ? "manual" : "",
        fmt(ev.t, 2) + " s  " + ev.name + " (" + ev.kind + ")" + (ev.detail ? ": " + ev.detail : ""));
      li.dataset.name = ev.name;
      $("events").append(li);
    }
    if (msg.path) pathPoints = msg.path;
    const off = st.ended;
    for (const id of ["pause", "resume", "slower", "faster"]) $(id).disabled = off || live.info.realtime;
    $("pause").disabled = $("pause").disabled || st.paused;
    $("resume").disabled = $("resume").disabled || !st.paused;
    $("end").disabled = off;
    for (const b of document.querySelectorAll("#actions button")) b.disabled = off;
    document.body.dataset.state = off ? "ended" : st.paused ? "paused" : "running";
    if (off) {
      const b = $("banner");
      b.hidden = false;
      b.textContent = "Session ended (" + st.ended_by + ") at t = " + fmt(st.t, 1) +
        " s. The run is judged and reported now: the terminal names the report.";
    }
  }

  // -- manual actions ---------------------------------------------------------------------------
  function makeActions(info) {
    const box = $("actions");
    if (!info.manual.length) {
      box.append(el("p", "note", "This test case declares no manual actions (manual: in its YAML)."));
    }
    for (const m of info.manual) {
      live.manualNames.add(m.name);
      const div = el("div", "action");
      const btn = el("button", "", m.label);
      btn.type = "button";
      btn.dataset.action = m.name;
      btn.title = m.action + ": " + JSON.stringify(m.spec);
      div.append(btn, " ", el("span", "what", m.action));
      const inputs = [];
      for (const [path, value] of Object.entries(m.editable)) {
        const lab = el("label", "", path + " ");
        const inp = document.createElement("input");
        inp.type = typeof value === "number" ? "number" : "text";
        inp.step = "any";
        inp.maxLength = 200;
        inp.value = String(value);
        inp.dataset.path = path;
        inp.dataset.kind = typeof value;
        lab.append(inp);
        div.append(document.createElement("br"), lab);
        inputs.push(inp);
      }
      btn.addEventListener("click", async () => {
        const values = {};
        for (const inp of inputs) {
          const k = inp.dataset.kind;
          if (k === "number" && (inp.value.trim() === "" || !isFinite(Number(inp.value)))) {
            note(m.name + ": " + inp.dataset.path + " needs a number", true);
            return;
          }
          values[inp.dataset.path] = k === "number" ? Number(inp.value) :
            k === "boolean" ? inp.value === "true" : inp.value;
        }
        try { note(await post("/api/action", { name: m.name, values })); }
        catch (e) { note(m.name + ": " + e.message, true); }
      });
      box.append(div);
    }
  }

  function makeControls() {
    for (const op of ["pause", "resume", "faster", "slower", "end"]) {
      $(op).addEventListener("click", async () => {
        try { note(await post("/api/control", { op })); }
        catch (e) { note(op + ": " + e.message, true); }
      });
    }
  }

  // -- the stream ----------------------------------------------------------------------------
  function reset() {
    live.t = []; live.cols = {}; live.rows = 0; live.events = [];
    $("events").replaceChildren();
  }

  function connect() {
    const es = new EventSource("/api/stream" + query);
    es.onopen = reset; // a reconnected stream starts again from the first row
    es.onmessage = (e) => {
      const msg = JSON.parse(e.data);
      if (msg.reset) { live.t = []; live.cols = {}; } // the bench thinned its rows: all again
      append(msg.series);
      redrawPlots();
      drawTrack();
      showState(msg);
    };
    es.addEventListener("end", () => { live.ended = true; es.close(); });
    es.onerror = () => {
      if (live.ended) { es.close(); return; }
      const b = $("banner");
      b.hidden = false;
      b.textContent = "Connection to the bench lost; retrying...";
    };
  }

  async function main() {
    const r = await fetch("/api/info" + query);
    if (!r.ok) { document.body.textContent = "hilbench live: " + r.status + " (token?)"; return; }
    const info = await r.json();
    live.info = info;
    $("case-id").textContent = info.id;
    $("case-title").textContent = info.title;
    $("of").textContent = info.duration ? " of " + info.duration : "";
    makePlots(info);
    makeActions(info);
    makeControls();
    connect();
  }
  main();
})();

// The replay page's behaviour. Reads the JSON embedded in #trace-data (built by
// icarus/inspect/replay.py): map = static scene, signals = [[x, y, key]], goals = literal table,
// frames = [{c, a: [x, y, heading], s: [speed, status, level], cars: [[x, y, h, crashed]], peds: [[x, y, alive]],
// sig: one char per signal (g/y/r/-), g: [[goal, priority, degree, satisfied, status, since]],
// act: [[text, goal]], ev: [text], and when present sv: [line] (the solver's stack, lines by index
// into data.lines), d: stack depth, imp/wait: [goal text], w: [line] (a classic world's state),
// b: [[belief, degree]] (index into data.beliefs)}]. data.city is false for a run outside the city:
// no map then. World metres, x east, y north, compass headings.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("trace-data").textContent);
  const frames = data.frames;
  const map = data.map;
  const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                   "#7f7f7f", "#bcbd22", "#17becf"];
  const SIGNAL = { g: "#2ca02c", y: "#f2b705", r: "#e03131" };
  const STOP = "#b00020";
  const CAR_L = 4.6, CAR_W = 1.9;
  const state = { index: 0, timer: null, zoom: 1 };
  const $ = (id) => document.getElementById(id);
  const colourOf = (goal) => PALETTE[goal % PALETTE.length];

  // priority[goal][frame] (null when not nominated), for the timeline
  const priority = data.goals.map(() => frames.map(() => null));
  let maxPriority = 0;
  frames.forEach((f, i) => f.g.forEach((g) => {
    const p = g[1];
    if (p !== null && (priority[g[0]][i] === null || p > priority[g[0]][i])) priority[g[0]][i] = p;
    if (p !== null && p > maxPriority) maxPriority = p;
  }));
  maxPriority = maxPriority > 0 ? maxPriority * 1.1 : 1;
  const maxDepth = frames.reduce((m, f) => Math.max(m, f.d || 0), 0);
  const hasSolver = frames.some((f) => f.sv);

  // ---------------------------------------------------------------- the map
  function view(canvas, frame) {
    const b = map.bounds;
    let cx = (b[0] + b[2]) / 2, cy = (b[1] + b[3]) / 2;
    let half = Math.max(b[2] - b[0], b[3] - b[1]) / 2;
    if ($("follow").checked && frame.a) { cx = frame.a[0]; cy = frame.a[1]; half = 90; }
    half = half / state.zoom;
    const s = canvas.width / (2 * half);
    return { x: (x) => (x - cx) * s + canvas.width / 2, y: (y) => canvas.height / 2 - (y - cy) * s, s: s };
  }

  function rect(ctx, t, r, colour) {
    ctx.fillStyle = colour;
    ctx.fillRect(t.x(r[0]), t.y(r[3]), (r[2] - r[0]) * t.s, (r[3] - r[1]) * t.s);
  }

  function vehicle(ctx, t, x, y, heading, colour, outline) {
    const h = heading * Math.PI / 180, fx = Math.sin(h), fy = Math.cos(h), rx = fy, ry = -fx;
    ctx.beginPath();
    [[1, 1], [1, -1], [-1, -1], [-1, 1]].forEach(([a, b], k) => {
      const px = t.x(x + fx * a * CAR_L / 2 + rx * b * CAR_W / 2);
      const py = t.y(y + fy * a * CAR_L / 2 + ry * b * CAR_W / 2);
      if (k === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    });
    ctx.closePath();
    ctx.fillStyle = colour;
    ctx.fill();
    if (outline) { ctx.strokeStyle = "#000"; ctx.lineWidth = 1; ctx.stroke(); }
  }

  function drawMap(frame) {
    const canvas = $("map"), ctx = canvas.getContext("2d"), t = view(canvas, frame);
    ctx.fillStyle = "#cfd8c4";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    map.sidewalks.forEach((w) => {
      rect(ctx, t, w, "#b9b6ad");
      rect(ctx, t, [w[0] + w[4], w[1] + w[4], w[2] - w[4], w[3] - w[4]], "#cfd8c4");
    });
    map.buildings.forEach((r) => rect(ctx, t, r, "#c9a77c"));
    map.roads.forEach((r) => rect(ctx, t, r, "#555a5f"));
    map.crosswalks.forEach((r) => rect(ctx, t, r, "rgba(232,232,232,0.55)"));
    map.lines.forEach((l) => {
      ctx.strokeStyle = l[4] ? "#f2c744" : "#f4f4f4";
      ctx.lineWidth = l[4] ? 1.5 : 1;
      ctx.setLineDash(l[4] ? [] : [6, 6]);
      ctx.beginPath(); ctx.moveTo(t.x(l[0]), t.y(l[1])); ctx.lineTo(t.x(l[2]), t.y(l[3])); ctx.stroke();
    });
    ctx.setLineDash([]);
    (map.stops || []).forEach((s) => {              // stop signs: red octagons with a white rim
      const r = Math.max(3, 1.4 * t.s);
      ctx.beginPath();
      for (let k = 0; k < 8; k++) {
        const a = Math.PI / 8 + k * Math.PI / 4;
        const px = t.x(s[0]) + r * Math.cos(a), py = t.y(s[1]) + r * Math.sin(a);
        if (k === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
      }
      ctx.closePath();
      ctx.fillStyle = STOP; ctx.fill();
      ctx.strokeStyle = "#f4f4f4"; ctx.lineWidth = 1; ctx.stroke();
    });
    data.signals.forEach((s, i) => {
      const colour = SIGNAL[frame.sig.charAt(i)];
      if (!colour) return;
      ctx.fillStyle = colour;
      ctx.beginPath(); ctx.arc(t.x(s[0]), t.y(s[1]), Math.max(2, 1.1 * t.s), 0, 2 * Math.PI); ctx.fill();
    });
    frame.cars.forEach((c) => vehicle(ctx, t, c[0], c[1], c[2], c[3] ? "#222" : "#9aa4b1", false));
    frame.peds.forEach((p) => {
      ctx.fillStyle = p[2] ? "#1f5fbf" : "rgba(31,95,191,0.4)";
      ctx.beginPath(); ctx.arc(t.x(p[0]), t.y(p[1]), Math.max(2, 0.9 * t.s), 0, 2 * Math.PI); ctx.fill();
    });
    if (frame.a) vehicle(ctx, t, frame.a[0], frame.a[1], frame.a[2], "#d62728", true);
    (frame.lab || []).forEach((l) => {            // the objects the current goals name
      ctx.font = "bold 11px sans-serif";
      ctx.lineWidth = 3; ctx.strokeStyle = "rgba(255,255,255,0.9)"; ctx.fillStyle = "#111";
      const x = t.x(l[0]) + 6, y = t.y(l[1]) - 6;
      ctx.strokeText(l[2], x, y); ctx.fillText(l[2], x, y);
    });
  }

  // ---------------------------------------------------------------- the timeline
  const PAD = { left: 52, right: 12, top: 10, bottom: 22 };
  function timelineX(canvas, i) {
    const span = Math.max(1, frames.length - 1);
    return PAD.left + (canvas.width - PAD.left - PAD.right) * i / span;
  }
  function timelineY(canvas, p) {
    return canvas.height - PAD.bottom - (canvas.height - PAD.top - PAD.bottom) * p / maxPriority;
  }

  function drawTimeline() {
    const canvas = $("timeline"), ctx = canvas.getContext("2d");
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.strokeStyle = "#bbb"; ctx.lineWidth = 1; ctx.fillStyle = "#444"; ctx.font = "11px sans-serif";
    ctx.beginPath();
    ctx.moveTo(PAD.left, PAD.top); ctx.lineTo(PAD.left, canvas.height - PAD.bottom);
    ctx.lineTo(canvas.width - PAD.right, canvas.height - PAD.bottom); ctx.stroke();
    const depthY = (d) => canvas.height - PAD.bottom - (canvas.height - PAD.top - PAD.bottom) * d / (maxDepth * 1.1);
    if (data.goals.length || !maxDepth) {
      for (let k = 0; k <= 4; k++) {
        const p = maxPriority * k / 4;
        ctx.fillText(p.toFixed(2), 4, timelineY(canvas, p) + 4);
      }
    } else {                                                    // no goals: the left scale is the depth
      const step = Math.max(1, Math.ceil(maxDepth / 5));
      for (let d = 0; d <= maxDepth; d += step) ctx.fillText("depth " + d, 2, depthY(d) + 4);
    }
    if (frames.length) {
      ctx.fillText("cycle " + frames[0].c, PAD.left, canvas.height - 6);
      const last = "cycle " + frames[frames.length - 1].c;
      ctx.fillText(last, canvas.width - PAD.right - ctx.measureText(last).width, canvas.height - 6);
    }
    priority.forEach((row, goal) => {
      ctx.strokeStyle = ctx.fillStyle = colourOf(goal);
      ctx.lineWidth = 2;
      ctx.beginPath();
      row.forEach((p, i) => {
        if (p === null) return;
        const x = timelineX(canvas, i), y = timelineY(canvas, p);
        if (i === 0 || row[i - 1] === null) {
          ctx.moveTo(x, y);
          ctx.fillRect(x - 2.5, y - 2.5, 5, 5);          // nominated
        } else {
          ctx.lineTo(x, timelineY(canvas, row[i - 1]));   // a priority holds until the next cycle
          ctx.lineTo(x, y);
        }
      });
      ctx.stroke();
      ctx.lineWidth = 1.5;
      row.forEach((p, i) => {
        if (i === 0 || p !== null || row[i - 1] === null) return;
        const x = timelineX(canvas, i), y = timelineY(canvas, row[i - 1]);   // retracted
        ctx.beginPath(); ctx.moveTo(x - 4, y - 4); ctx.lineTo(x + 4, y + 4);
        ctx.moveTo(x - 4, y + 4); ctx.lineTo(x + 4, y - 4); ctx.stroke();
      });
    });
    if (maxDepth > 0) {                                         // the problem stack's depth, right scale
      ctx.strokeStyle = "#888"; ctx.lineWidth = 1.5;
      ctx.beginPath();
      frames.forEach((f, i) => {
        const x = timelineX(canvas, i), y = depthY(f.d || 0);
        if (i === 0) ctx.moveTo(x, y); else { ctx.lineTo(x, depthY(frames[i - 1].d || 0)); ctx.lineTo(x, y); }
      });
      ctx.stroke();
      ctx.fillStyle = "#666";
      const label = "depth " + maxDepth;
      ctx.fillText(label, canvas.width - PAD.right - ctx.measureText(label).width, depthY(maxDepth) - 3);
    }
    ctx.strokeStyle = "#999"; ctx.lineWidth = 1;                // a tick under each cycle with events
    frames.forEach((f, i) => {
      if (!f.ev.length) return;
      const ex = timelineX(canvas, i);
      ctx.beginPath(); ctx.moveTo(ex, canvas.height - PAD.bottom); ctx.lineTo(ex, canvas.height - PAD.bottom + 5); ctx.stroke();
    });
    const x = timelineX(canvas, state.index);
    ctx.strokeStyle = "#000"; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(x, PAD.top); ctx.lineTo(x, canvas.height - PAD.bottom); ctx.stroke();
  }

  // ---------------------------------------------------------------- the side panel
  function cell(row, text, cls) {
    const td = document.createElement("td");
    td.textContent = text;
    if (cls) td.className = cls;
    row.appendChild(td);
    return td;
  }
  const fmt = (v) => (v === null || v === undefined ? "" : Number(v).toFixed(3));

  function drawSide(frame) {
    const s = frame.s || [null, "", null];
    $("agent").textContent = (s[0] === null ? "speed ?" : "speed " + s[0].toFixed(1) + " m/s") +
      (s[1] ? ", status " + s[1] : "") + (s[2] === null ? "" : ", level " + s[2]);
    const body = $("goals").tBodies[0];
    body.textContent = "";
    frame.g.forEach((g) => {
      const tr = document.createElement("tr");
      if (g[3]) tr.className = "satisfied";
      const name = cell(tr, data.goals[g[0]], "goal");
      const sw = document.createElement("span");
      sw.className = "swatch"; sw.style.background = colourOf(g[0]);
      name.prepend(sw);
      cell(tr, fmt(g[1])); cell(tr, fmt(g[2])); cell(tr, g[3] ? "yes" : "no");
      cell(tr, g[4]); cell(tr, g[5] === null || g[5] === undefined ? "" : String(g[5]));
      body.appendChild(tr);
    });
    fillList($("actions"), frame.act.map((a) => a[0] + (a[1] >= 0 ? "  for " + data.goals[a[1]] : "")), "no actions");
    fillList($("events"), frame.ev, "none");
    fillList($("impasses"), (frame.imp || []).map((g) => "impasse " + g).concat((frame.wait || []).map((g) => "waiting " + g)), "none");
    $("solver").textContent = frame.sv ? frame.sv.map((k) => data.lines[k]).join("\n") : "(the solver did not work this cycle)";
    if (!data.city) {
      fillList($("world"), (frame.w || []).map((k) => data.lines[k]), "no state recorded");
      fillList($("beliefs"), (frame.b || []).map((b) => data.beliefs[b[0]] + "  " + fmt(b[1])), "none");
    }
  }

  function fillList(list, items, empty) {
    list.textContent = "";
    (items.length ? items : [empty]).forEach((text) => {
      const li = document.createElement("li");
      li.textContent = text;
      list.appendChild(li);
    });
  }

  // ---------------------------------------------------------------- playing
  function show(index) {
    if (!frames.length) { $("cycle").textContent = "none (empty trace)"; return; }
    state.index = Math.max(0, Math.min(frames.length - 1, index));
    const frame = frames[state.index];
    $("cycle").textContent = String(frame.c);
    $("position").textContent = "(" + (state.index + 1) + " of " + frames.length + ")";
    $("scrub").value = String(state.index);
    if (data.city) drawMap(frame);
    drawSide(frame);
    drawTimeline();
  }

  function pause() {
    if (state.timer !== null) clearInterval(state.timer);
    state.timer = null;
    $("play").innerHTML = "&#9654; play";
  }

  function play() {
    if (state.index >= frames.length - 1) show(0);
    state.timer = setInterval(() => {
      if (state.index >= frames.length - 1) pause(); else show(state.index + 1);
    }, 1000 / Number($("speed").value));
    $("play").innerHTML = "&#10074;&#10074; pause";
  }

  $("play").addEventListener("click", () => (state.timer === null ? play() : pause()));
  $("forward").addEventListener("click", () => { pause(); show(state.index + 1); });
  $("back").addEventListener("click", () => { pause(); show(state.index - 1); });
  $("scrub").max = String(Math.max(0, frames.length - 1));
  $("scrub").addEventListener("input", (e) => { pause(); show(Number(e.target.value)); });
  $("speed").addEventListener("change", () => { if (state.timer !== null) { pause(); play(); } });
  $("follow").addEventListener("change", () => show(state.index));
  $("zoomin").addEventListener("click", () => { state.zoom *= 1.5; show(state.index); });
  $("zoomout").addEventListener("click", () => { state.zoom /= 1.5; show(state.index); });
  $("timeline").addEventListener("click", (e) => {
    const canvas = $("timeline"), box = canvas.getBoundingClientRect();
    const x = (e.clientX - box.left) * canvas.width / box.width;
    const span = canvas.width - PAD.left - PAD.right;
    pause();
    show(Math.round((x - PAD.left) / span * Math.max(1, frames.length - 1)));
  });
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "INPUT" || e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); $("play").click(); }
    else if (e.key === "ArrowRight") $("forward").click();
    else if (e.key === "ArrowLeft") $("back").click();
  });

  if (!data.city) {                                   // no map: the world's state and the beliefs instead
    ["mapbox", "mapcontrols", "agentbox"].forEach((id) => { $(id).hidden = true; });
    $("mind").hidden = false;
    $("beliefbox").hidden = !frames.some((f) => f.b);
  }
  $("solverbox").hidden = !hasSolver;
  if (!data.goals.length && maxDepth) $("timelinetitle").textContent = "the problem stack's depth over the run";
  $("impassebox").hidden = !frames.some((f) => f.imp || f.wait);
  const legend = $("legend");
  data.goals.forEach((goal, i) => {
    const item = document.createElement("span");
    const sw = document.createElement("span");
    sw.className = "swatch"; sw.style.background = colourOf(i);
    item.appendChild(sw);
    item.appendChild(document.createTextNode(goal));
    legend.appendChild(item);
  });
  // toCanvas(x, y): where a world point is drawn on the map for the cycle shown (for tests)
  const toCanvas = (x, y) => { const t = view($("map"), frames[state.index] || {}); return [t.x(x), t.y(y)]; };
  window.icarusReplay = { state: state, show: show, frames: frames, toCanvas: toCanvas };
  show(0);
})();

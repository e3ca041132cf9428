// Primary flight display of the tiltwing pilot station. Data: the JSON frames of /station/pfd
// (tiltwing_station.pfd_view: SI units and radians; degrees only on the display). Input: keys and
// the browser Gamepad API -> tiltwing_msgs/PilotHand in JSON on the hand topic (config.json
// hand_topic: /pilot/hand, or /NS/pilot/hand in a namespace), sent at the station's rate while the
// page has the focus; hand off on release, blur, hide and close.
"use strict";

const DEG = 180 / Math.PI;
const pfd = {
  frame: null, cfg: null, drawn: {}, lat: [], sent: 0, focused: document.hasFocus(),
  hand: { hand_on: false, mode: [1, 1, 1], position: [0, 0, 0], dh: 0 }, keyTimes: [],
};
window.pfd = pfd;

const cv = document.getElementById("pfd");
const g = cv.getContext("2d");
const $ = (id) => document.getElementById(id);

// ---------- input ----------
const held = new Set();
const KEYS = { w: [0, 1], arrowup: [0, 1], s: [0, -1], arrowdown: [0, -1], d: [1, 1], arrowright: [1, 1],
               a: [1, -1], arrowleft: [1, -1], e: [2, 1], q: [2, -1] };
const HEAVE = { r: 1, f: -1, v: 0 };
let shift = false, heave = 0, padHeaveLast = [false, false, false];

function keyInput() {
  const pos = [0, 0, 0];
  const full = shift ? 1.0 : 0.6;
  for (const k of held) if (KEYS[k]) pos[KEYS[k][0]] += KEYS[k][1] * full;
  return { on: [...held].some((k) => KEYS[k]), pos: pos.map((v) => Math.max(-1, Math.min(1, v))) };
}

function padInput() {
  const pads = navigator.getGamepads ? navigator.getGamepads() : [];
  for (const p of pads) {
    if (!p || !p.connected) continue;
    const ax = (i) => (p.axes.length > i && Math.abs(p.axes[i]) > 0.05 ? p.axes[i] : 0);
    const pos = [-ax(1), ax(0), ax(2)];            // up on the stick is - in the Gamepad API
    const b = (i) => p.buttons.length > i && p.buttons[i].pressed;
    const now = [b(12), b(13), b(0)];              // d-pad up climb, down sink, A hold (set on press)
    if (now[0] && !padHeaveLast[0]) heave = 1;
    if (now[1] && !padHeaveLast[1]) heave = -1;
    if (now[2] && !padHeaveLast[2]) heave = 0;
    padHeaveLast = now;
    return { on: pos.some((v) => v !== 0), pos, id: p.id };
  }
  return { on: false, pos: [0, 0, 0] };
}

function currentHand() {
  const k = keyInput(), p = padInput();
  const src = k.on ? k : p;
  return { hand_on: src.on, mode: [1, 1, 1], position: src.pos, dh: heave, source: k.on ? "keys" : (p.on ? "gamepad" : "-") };
}

function handTopic() { return (pfd.cfg && pfd.cfg.hand_topic) || "/pilot/hand"; }

function send(hand) {
  if (!client) return;
  const msg = { hand_on: hand.hand_on, mode: hand.mode, position: hand.position, dh: hand.dh };
  if (client.publishJson(handTopic(), msg)) { pfd.sent += 1; pfd.hand = msg; pfd.lastSendMs = performance.now(); }
}

function tick() {
  if (!pfd.focused || !document.hasFocus() || document.visibilityState !== "visible") return;
  const h = currentHand();
  pfd.source = h.source;
  send(h);
}

function handOff() {
  held.clear(); heave = 0;
  send({ hand_on: false, mode: [1, 1, 1], position: [0, 0, 0], dh: 0 });
}

window.addEventListener("keydown", (ev) => {
  const k = ev.key.toLowerCase(); shift = ev.shiftKey;
  if (KEYS[k] || k in HEAVE) ev.preventDefault();
  if (k in HEAVE) heave = HEAVE[k];
  if (!held.has(k)) { held.add(k); pfd.keyTimes.push(performance.timeOrigin + performance.now()); tick(); }
});
window.addEventListener("keyup", (ev) => { held.delete(ev.key.toLowerCase()); shift = ev.shiftKey; tick(); });
window.addEventListener("focus", () => { pfd.focused = true; });
window.addEventListener("blur", () => { pfd.focused = false; handOff(); });
document.addEventListener("visibilitychange", () => { if (document.visibilityState !== "visible") handOff(); });
window.addEventListener("pagehide", handOff);
cv.addEventListener("mousedown", () => { pfd.focused = true; cv.focus(); });

// ---------- data ----------
let client = null;
function onMessage(topic, payload) {
  if (topic !== "/station/pfd") return;
  pfd.frame = JSON.parse(new TextDecoder().decode(payload));
  pfd.frames = (pfd.frames || 0) + 1;
}

fetch("config.json").then((r) => r.json()).then((cfg) => {
  pfd.cfg = cfg;
  client = new FoxgloveClient(`ws://${location.hostname}:${cfg.ws_port}`, ["/station/pfd"], onMessage,
                              (s) => { $("ro-link").textContent = s; });
  client.advertise(handTopic(), "tiltwing_msgs/msg/PilotHand");
  setInterval(tick, 1000 / (cfg.send_rate_hz || 50));
  requestAnimationFrame(draw);
});

// ---------- drawing ----------
const C = { sky: "#2a6fc9", ground: "#7a4b21", white: "#fff", amber: "#f5b400", green: "#19c43b",
            red: "#e33", magenta: "#e3e", cyan: "#3dd", grey: "#888", panel: "#1a1a1a" };

function text(s, x, y, color = C.white, align = "center", font = "14px monospace") {
  g.fillStyle = color; g.font = font; g.textAlign = align; g.textBaseline = "middle"; g.fillText(s, x, y);
}

function adi(f, cx, cy, r) {
  const pxPerDeg = 6;
  g.save();
  g.beginPath(); g.rect(cx - r, cy - r, 2 * r, 2 * r); g.clip();
  g.translate(cx, cy); g.rotate(-f.phi_rad);
  g.translate(0, f.theta_rad * DEG * pxPerDeg);
  g.fillStyle = C.sky; g.fillRect(-3 * r, -6 * r, 6 * r, 6 * r);
  g.fillStyle = C.ground; g.fillRect(-3 * r, 0, 6 * r, 6 * r);
  g.strokeStyle = C.white; g.lineWidth = 2;
  g.beginPath(); g.moveTo(-3 * r, 0); g.lineTo(3 * r, 0); g.stroke();
  g.lineWidth = 1;
  for (let p = -30; p <= 30; p += 5) {
    if (p === 0) continue;
    const y = -p * pxPerDeg, w = p % 10 === 0 ? 60 : 30;
    g.beginPath(); g.moveTo(-w, y); g.lineTo(w, y); g.stroke();
    if (p % 10 === 0) { text(String(Math.abs(p)), -w - 16, y); text(String(Math.abs(p)), w + 16, y); }
  }
  g.restore();
  // roll scale and pointer, fixed aircraft symbol
  g.save(); g.translate(cx, cy);
  g.strokeStyle = C.white; g.lineWidth = 2;
  for (const a of [-60, -45, -30, -20, -10, 0, 10, 20, 30, 45, 60]) {
    const t = (a - 90) / DEG, l = a % 30 === 0 ? 14 : 8;
    g.beginPath(); g.moveTo((r - 4) * Math.cos(t), (r - 4) * Math.sin(t));
    g.lineTo((r - 4 - l) * Math.cos(t), (r - 4 - l) * Math.sin(t)); g.stroke();
  }
  g.rotate(-f.phi_rad);
  g.fillStyle = C.white; g.beginPath(); g.moveTo(0, -r + 20); g.lineTo(-7, -r + 32); g.lineTo(7, -r + 32); g.fill();
  g.restore();
  g.strokeStyle = C.amber; g.lineWidth = 4;
  g.beginPath(); g.moveTo(cx - 90, cy); g.lineTo(cx - 30, cy); g.lineTo(cx - 30, cy + 10); g.stroke();
  g.beginPath(); g.moveTo(cx + 90, cy); g.lineTo(cx + 30, cy); g.lineTo(cx + 30, cy + 10); g.stroke();
  g.fillStyle = C.amber; g.fillRect(cx - 4, cy - 4, 8, 8);
}

function tape(x, y, w, h, value, pxPer, step, marks, bands, label, fmt) {
  g.save();
  g.fillStyle = C.panel; g.fillRect(x, y, w, h);
  g.beginPath(); g.rect(x, y, w, h); g.clip();
  const cy = y + h / 2, ypos = (v) => cy - (v - value) * pxPer;
  for (const [lo, hi, color] of bands) {
    g.fillStyle = color; const a = ypos(hi), b = ypos(lo); g.fillRect(x + w - 8, a, 8, b - a);
  }
  g.strokeStyle = C.white; g.lineWidth = 1;
  const first = Math.floor((value - h / 2 / pxPer) / step) * step;
  for (let v = first; v <= value + h / 2 / pxPer; v += step) {
    const yy = ypos(v);
    g.beginPath(); g.moveTo(x + w - 18, yy); g.lineTo(x + w - 8, yy); g.stroke();
    text(fmt(v), x + w - 24, yy, C.white, "right", "12px monospace");
  }
  for (const [v, name, color] of marks) {
    const yy = ypos(v);
    g.strokeStyle = color; g.lineWidth = 3;
    g.beginPath(); g.moveTo(x, yy); g.lineTo(x + w - 8, yy); g.stroke();
    text(name, x + 4, yy - 9, color, "left", "11px monospace");
  }
  g.restore();
  g.strokeStyle = C.white; g.lineWidth = 2; g.strokeRect(x, cy - 14, w, 28);
  g.fillStyle = "#000"; g.fillRect(x + 1, cy - 13, w - 2, 26);
  text(fmt(value, true), x + w / 2, cy, C.white, "center", "bold 16px monospace");
  text(label, x + w / 2, y - 12, C.grey, "center", "12px monospace");
}

function headingTape(x, y, w, h, psiDeg) {
  g.save(); g.fillStyle = C.panel; g.fillRect(x, y, w, h);
  g.beginPath(); g.rect(x, y, w, h); g.clip();
  const pxPer = 4, cx = x + w / 2;
  g.strokeStyle = C.white;
  for (let d = Math.floor((psiDeg - 60) / 5) * 5; d <= psiDeg + 60; d += 5) {
    const xx = cx + (d - psiDeg) * pxPer, dd = ((d % 360) + 360) % 360;
    g.beginPath(); g.moveTo(xx, y); g.lineTo(xx, y + (d % 10 === 0 ? 12 : 6)); g.stroke();
    if (d % 30 === 0) text({ 0: "N", 90: "E", 180: "S", 270: "W" }[dd] || String(dd / 10), xx, y + 24, C.white, "center", "12px monospace");
  }
  g.restore();
  g.fillStyle = "#000"; g.fillRect(cx - 28, y - 22, 56, 20); g.strokeStyle = C.white; g.strokeRect(cx - 28, y - 22, 56, 20);
  text(String(Math.round(((psiDeg % 360) + 360) % 360)).padStart(3, "0"), cx, y - 12, C.white, "center", "bold 15px monospace");
}

function vsi(x, y, h, vs) {
  g.fillStyle = C.panel; g.fillRect(x, y, 30, h);
  const cy = y + h / 2, s = h / 2 / 10;       // +-10 m/s full scale
  g.strokeStyle = C.grey;
  for (const v of [-10, -5, 0, 5, 10]) { g.beginPath(); g.moveTo(x, cy - v * s); g.lineTo(x + 8, cy - v * s); g.stroke(); }
  const v = Math.max(-10, Math.min(10, vs));
  g.fillStyle = C.green; g.fillRect(x + 12, Math.min(cy, cy - v * s), 10, Math.abs(v * s));
  text(vs.toFixed(1), x + 15, y + h + 12, C.white, "center", "12px monospace");
  text("VS m/s", x + 15, y - 12, C.grey, "center", "12px monospace");
}

function tiltGauge(x, y, tilt) {
  text("wing tilt", x + 70, y - 14, C.grey);
  ["front", "rear"].forEach((name, i) => {
    const cx = x + 30 + i * 80, cy = y + 40;
    g.strokeStyle = C.grey; g.beginPath(); g.arc(cx, cy, 30, -Math.PI / 2, 0); g.stroke();
    g.strokeStyle = C.cyan; g.lineWidth = 3;
    g.beginPath(); g.moveTo(cx, cy); g.lineTo(cx + 30 * Math.cos(-tilt[i]), cy + 30 * Math.sin(-tilt[i])); g.stroke();
    g.lineWidth = 1;
    text(`${name} ${(tilt[i] * DEG).toFixed(0)}°`, cx + 10, cy + 14, C.white, "center", "12px monospace");
  });
}

function stickCue(x, y, size, f) {
  // tab:ffb: the stick position, its zero point delta_0 and the resistance R per axis
  const st = f.stick || { dx: 0, dy: 0, dz: 0, dh: 0, hand_on: false };
  const cue = f.cue || { zero_point: [0, 0, 0], resistance: [0, 0, 0], base_resistance: 0 };
  const half = size / 2, cx = x + half, cy = y + half;
  text("active stick", cx, y - 14, C.grey);
  g.fillStyle = C.panel; g.fillRect(x, y, size, size);
  g.strokeStyle = C.grey; g.strokeRect(x, y, size, size);
  g.beginPath(); g.moveTo(cx, y); g.lineTo(cx, y + size); g.moveTo(x, cy); g.lineTo(x + size, cy); g.stroke();
  // resistance bars: x along the right edge, y along the bottom edge (base + cue, [0, 1])
  const rx = Math.min(1, cue.base_resistance + cue.resistance[0]), ry = Math.min(1, cue.base_resistance + cue.resistance[1]);
  g.fillStyle = C.amber; g.fillRect(x + size + 6, y + size * (1 - rx), 8, size * rx);
  g.fillRect(x, y + size + 6, size * ry, 8);
  text(`R_x ${rx.toFixed(2)}`, x + size + 30, y + size + 10, C.amber, "center", "11px monospace");
  text(`R_y ${ry.toFixed(2)}`, x + 30, y + size + 24, C.amber, "center", "11px monospace");
  // zero point delta_0 (magenta cross) and the stick (green dot; hollow: hand off)
  const px = (v) => cx + v * half, py = (v) => cy - v * half;
  g.strokeStyle = C.magenta; g.lineWidth = 2;
  const zx = px(cue.zero_point[1]), zy = py(cue.zero_point[0]);
  g.beginPath(); g.moveTo(zx - 8, zy); g.lineTo(zx + 8, zy); g.moveTo(zx, zy - 8); g.lineTo(zx, zy + 8); g.stroke();
  g.strokeStyle = C.green; g.fillStyle = C.green;
  g.beginPath(); g.arc(px(st.dy), py(st.dx), 7, 0, 2 * Math.PI); st.hand_on ? g.fill() : g.stroke();
  g.lineWidth = 1;
  // the hand this page sends (white ring)
  const h = pfd.hand;
  g.strokeStyle = C.white; g.beginPath(); g.arc(px(h.position[1]), py(h.position[0]), 11, 0, 2 * Math.PI); g.stroke();
  // yaw twist z
  const zy0 = y + size + 44;
  g.fillStyle = C.panel; g.fillRect(x, zy0, size, 12);
  g.fillStyle = C.magenta; g.fillRect(px(cue.zero_point[2]) - 1, zy0 - 3, 3, 18);
  g.fillStyle = C.green; g.fillRect(px(st.dz) - 4, zy0, 8, 12);
  text("twist z", cx, zy0 + 24, C.grey, "center", "11px monospace");
  // heave switch
  const dh = st.dh > 0.5 ? "CLIMB" : st.dh < -0.5 ? "SINK" : "HOLD";
  text(`heave ${dh}`, cx, zy0 + 44, st.dh === 0 ? C.white : C.cyan, "center", "bold 14px monospace");
  text(st.hand_on ? "HAND ON" : "HAND OFF", cx, zy0 + 64, st.hand_on ? C.green : C.grey, "center", "bold 14px monospace");
}

function draw() {
  requestAnimationFrame(draw);
  const f = pfd.frame, cfg = pfd.cfg;
  if (!f || !cfg) return;
  if (pfd.drawn.seq === f.seq && pfd.drawn.hand === pfd.sent) return;
  g.clearRect(0, 0, cv.width, cv.height);
  const sp = cfg.speeds;
  // phase annunciator
  const phaseColor = { HOVER: C.green, TRANSITION: C.amber, CRUISE: C.cyan }[f.phase_name] || C.white;
  g.strokeStyle = phaseColor; g.lineWidth = 2; g.strokeRect(360, 8, 200, 28);
  text(f.phase_name, 460, 22, phaseColor, "center", "bold 18px monospace");
  if (f.on_ground) text("ON GROUND", 620, 22, C.amber, "center", "bold 14px monospace");
  text(`t ${f.t_s.toFixed(1)} s   n_z ${(-f.n_z_g).toFixed(2)} g`, 200, 22, C.grey, "center", "13px monospace");
  adi(f, 460, 250, 190);
  tape(150, 60, 90, 380, f.v_cx_mps, 5, 5,
       [[sp.v_min_mps, "V_min", C.red], [sp.v_ht_mps, "V_h/t", C.amber], [sp.v_tc_mps, "V_t/c", C.amber], [sp.v_max_mps, "V_max", C.red]],
       [[sp.v_min_mps, sp.v_ht_mps, C.green], [sp.v_ht_mps, sp.v_tc_mps, C.amber], [sp.v_tc_mps, sp.v_max_mps, C.cyan],
        [sp.v_max_mps, sp.v_max_mps + 100, C.red], [sp.v_min_mps - 100, sp.v_min_mps, C.red]],
       "v^C_x m/s", (v, box) => (box ? v.toFixed(1) : v.toFixed(0)));
  tape(680, 60, 90, 380, f.h_m, 2, 10, [[0, "ground", C.amber]], [[-1000, 0, C.ground]], "h m",
       (v, box) => (box ? v.toFixed(1) : v.toFixed(0)));
  vsi(780, 60, 380, f.vs_mps);
  headingTape(270, 480, 380, 40, f.psi_rad * DEG);
  tiltGauge(130, 500, f.tilt_rad);
  stickCue(880, 70, 180, f);
  const now = performance.timeOrigin + performance.now();
  const latMs = now - f.wall_ns / 1e6;
  if (pfd.drawn.seq !== f.seq) { pfd.lat.push(latMs); if (pfd.lat.length > 5000) pfd.lat.shift(); }
  pfd.drawn = { seq: f.seq, hand: pfd.sent, t_s: f.t_s, phi_deg: f.phi_rad * DEG, theta_deg: f.theta_rad * DEG,
                psi_deg: f.psi_rad * DEG, v_cx_mps: f.v_cx_mps, h_m: f.h_m, phase: f.phase_name,
                stick: f.stick, cue: f.cue, at_ms: now };
  $("ro-t").textContent = f.t_s.toFixed(1);
  $("ro-v").textContent = f.v_cx_mps.toFixed(2);
  $("ro-h").textContent = f.h_m.toFixed(2);
  $("ro-phi").textContent = (f.phi_rad * DEG).toFixed(1);
  $("ro-theta").textContent = (f.theta_rad * DEG).toFixed(1);
  $("ro-psi").textContent = (f.psi_rad * DEG).toFixed(1);
  $("ro-phase").textContent = f.phase_name;
  $("ro-hand").textContent = pfd.hand.hand_on ? "on" : "off";
  $("ro-input").textContent = `${pfd.source || "-"} x ${pfd.hand.position[0].toFixed(2)} y ${pfd.hand.position[1].toFixed(2)} z ${pfd.hand.position[2].toFixed(2)} dh ${pfd.hand.dh}`;
  $("ro-lat").textContent = latMs.toFixed(0);
}

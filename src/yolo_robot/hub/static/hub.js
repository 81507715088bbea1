"use strict";
// The classroom page: polls /api/robots, draws one tile per robot, sends commands by HTTP.
const tiles = document.getElementById("tiles");
const message = document.getElementById("message");
const summary = document.getElementById("summary");
const groupsBox = document.getElementById("groups");
const openLogs = new Set();
let knownGroups = "";

function say(text) { message.textContent = text; }

async function post(path, body) {
  const init = { method: "POST", headers: { "Content-Type": "application/json" } };
  if (body !== undefined) init.body = JSON.stringify(body);
  const r = await fetch(path + (path.includes("?") ? "&" : "?") + "wait=2", init);
  const data = await r.json();
  if (!r.ok) throw new Error(data.error || r.statusText);
  return data;
}

function resultText(what, data) {
  const ok = Object.entries(data.results).filter(([, r]) => r.ok).map(([n]) => n);
  const bad = Object.entries(data.results).filter(([, r]) => !r.ok)
    .map(([n, r]) => `${n} (${r.error})`);
  let text = `${what}: ${ok.length} of ${data.targets.length} robot(s) confirmed`;
  if (bad.length) text += `; refused: ${bad.join(", ")}`;
  if (data.missing.length) text += `; no answer yet: ${data.missing.join(", ")}`;
  return text;
}

async function command(what, path, body) {
  try { say(resultText(what, await post(path, body))); }
  catch (e) { say(`${what} failed: ${e.message}`); }
}

document.getElementById("stop-all").addEventListener("click", () =>
  command("stop all", "/api/stop-all"));

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v; else if (k === "text") e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) if (c) e.append(c);
  return e;
}

function field(dl, name, value, title) {
  const dd = el("dd", { text: value ?? "—" });
  if (title) dd.title = title;
  dl.append(el("dt", { text: name }), dd);
}

// The robot panel's plain words (words.js); the log's names stay in the tooltips.
const words = window.yoloWords;

function sessionWords(robot) {
  if (robot.session_status === "unknown") return "not known: the robot is gone";
  return words.statusWords({ status: robot.session_status, end_reason: robot.end_reason,
    paused: robot.paused, held: robot.touched }).toLowerCase();
}

async function loadLogs(name, list) {
  const r = await fetch(`/api/robots/${encodeURIComponent(name)}/logs`);
  const sessions = await r.json();
  list.replaceChildren(...sessions.map((s) => el("li", {},
    el("a", { href: `/api/robots/${encodeURIComponent(name)}/logs/${s.session_id}.jsonl`,
              download: `${name}-${s.session_id}.jsonl`,
              text: `${s.started_at ? s.started_at.slice(0, 19).replace("T", " ") : s.session_id}` }),
    ` ${s.character || ""} · ${(s.bytes / 1024).toFixed(1)} KiB`)));
  if (!sessions.length) list.append(el("li", { text: "none yet" }));
}

function tile(robot) {
  const t = el("article", { class: `tile ${robot.status}`, "data-robot": robot.name });
  if (robot.color) t.style.setProperty("--tile", robot.color);
  const title = el("h2", {});
  const name = robot.panel_url
    ? el("a", { href: robot.panel_url, target: "_blank", rel: "noopener", text: robot.name,
                title: "open this robot's live view" })
    : el("span", { text: robot.name });
  title.append(name, el("span", { class: `badge ${robot.status}`, text: robot.status }));
  const light = el("span", { class: "light", title: "its light now" });
  light.style.background = robot.light ? robot.light.emitted : "#000";
  title.append(light);
  if (robot.touched) title.append(el("span", { class: "touched", text: "✋" }));
  t.append(title);
  const dl = el("dl", {});
  field(dl, "character", robot.character);
  // A stopped robot is doing nothing and is in no part of a story, whatever it last sent.
  const live = robot.session_status === "running";
  field(dl, "phase", !live || robot.phase == null ? null : words.phaseWords(robot.phase), robot.phase);
  if (live && robot.doing) field(dl, "doing", words.doingWords(robot.doing), words.technical(robot.doing));
  else field(dl, "doing", sessionWords(robot),
    [robot.session_status, robot.end_reason].filter(Boolean).join(": "));
  field(dl, "seen", robot.last_seen_s == null ? "never" : `${robot.last_seen_s.toFixed(1)} s ago`);
  field(dl, "log", `${robot.log.lines} lines collected`);
  if (robot.lock) field(dl, "locked by", robot.lock);
  if (robot.groups.length) field(dl, "groups", robot.groups.join(", "));
  t.append(dl);
  const base = `/api/robots/${encodeURIComponent(robot.name)}`;
  const stop = el("button", { class: "stop", text: "Stop" });
  stop.addEventListener("click", () => command(`stop ${robot.name}`, `${base}/stop`));
  const start = el("button", { text: "Start" });
  start.addEventListener("click", () => command(`start ${robot.name}`, `${base}/start`));
  const pick = el("select", { "aria-label": `character of ${robot.name}` });
  for (const c of robot.characters) {
    const o = el("option", { value: c, text: c });
    if (robot.character && c === robot.character.toLowerCase()) o.selected = true;
    pick.append(o);
  }
  pick.addEventListener("change", () =>
    command(`${robot.name} → ${pick.value}`, `${base}/character`, { character: pick.value }));
  t.append(el("div", { class: "controls" }, stop, start, pick));
  const details = el("details", {});
  const list = el("ul", {});
  details.append(el("summary", { text: "collected logs" }), list);
  details.open = openLogs.has(robot.name);
  details.addEventListener("toggle", () => {
    if (details.open) { openLogs.add(robot.name); loadLogs(robot.name, list); }
    else openLogs.delete(robot.name);
  });
  if (details.open) loadLogs(robot.name, list);
  t.append(details);
  return t;
}

// One robot's odd data costs its own tile, never the others' (nor their Stop buttons).
function safeTile(robot) {
  try {
    return tile(robot);
  } catch (e) {
    const t = el("article", { class: "tile lost", "data-robot": String(robot.name) });
    t.append(el("h2", { text: String(robot.name) }),
             el("p", { text: "this robot sends data the panel cannot show" }));
    return t;
  }
}

function drawGroups(robots) {
  const groups = [...new Set(robots.flatMap((r) => r.groups))].sort();
  if (groups.join() === knownGroups) return;
  knownGroups = groups.join();
  groupsBox.replaceChildren(...groups.map((g) => {
    const b = el("button", { text: `stop ${g}` });
    b.addEventListener("click", () =>
      command(`stop group ${g}`, `/api/groups/${encodeURIComponent(g)}/stop`));
    return b;
  }));
}

let drawn = "";
async function refresh() {
  try {
    const r = await fetch("/api/robots");
    const robots = await r.json();
    const counts = { online: 0, lost: 0, offline: 0 };
    for (const x of robots) counts[x.status] += 1;
    summary.textContent = `${robots.length} robot(s): ${counts.online} online, ` +
      `${counts.lost} lost, ${counts.offline} offline`;
    document.getElementById("empty").hidden = robots.length > 0;
    drawGroups(robots);
    // Redraw only what changed, but not while a character list is open under the pointer
    // (a clicked button keeps the focus: that must not freeze the tiles).
    const key = JSON.stringify(robots.map((x) => ({ ...x, last_seen_s: Math.round(x.last_seen_s) })));
    const picking = document.activeElement?.tagName === "SELECT" &&
      tiles.contains(document.activeElement);
    if (key !== drawn && !picking) {
      tiles.replaceChildren(...robots.map(safeTile));
      drawn = key;
    }
  } catch (e) {
    summary.textContent = "the hub does not answer";
  }
}
refresh();
setInterval(refresh, 500);

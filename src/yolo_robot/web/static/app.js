// The YOLO panel page: draws the play mat from the state stream and sends the child's hand.
// Plain JavaScript, no build step. Everything shown from the server goes through textContent.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const VIEW_W = 3.0; // metres of mat across the canvas
  const VIEW_H = 2.0;

  const yolo = {
    state: null, config: null, ws: null, trail: [], generation: -1,
    touchDownAt: null, whiteAt: null, frames: 0, errors: [],
    center: { x: 0, y: 0 }, scale: 100, holding: false,
  };
  window.yolo = yolo;

  // ---- connection ------------------------------------------------------------------
  let nextId = 1;
  function send(msg) {
    if (!yolo.ws || yolo.ws.readyState !== WebSocket.OPEN) return false;
    msg.id = nextId++;
    yolo.ws.send(JSON.stringify(msg));
    return true;
  }

  function connect() {
    const proto = location.protocol === "https:" ? "wss:" : "ws:";
    const ws = new WebSocket(`${proto}//${location.host}/ws${location.search}`);
    yolo.ws = ws;
    ws.onopen = () => setConn(true);
    ws.onclose = () => { setConn(false); setTimeout(connect, 1000); };
    ws.onmessage = (ev) => {
      const msg = JSON.parse(ev.data);
      if (msg.type === "state") onState(msg);
      else if (msg.type === "config") onConfig(msg);
      else if (msg.type === "error") onError(msg);
      else if (msg.type === "ok") onOk(msg);
    };
  }

  function setConn(on) {
    const el = $("conn");
    el.textContent = on ? "connected" : "offline";
    el.className = "pill " + (on ? "on" : "off");
  }

  // ---- messages from the server -----------------------------------------------------
  function onConfig(cfg) {
    yolo.config = cfg;
    const sel = $("character-select");
    sel.replaceChildren();
    let found = false;
    for (const name of cfg.characters) {
      const o = new Option(name, name);
      if (cfg.character_source === `${name}.toml`) { o.selected = true; found = true; }
      sel.add(o);
    }
    if (!found) {
      const o = new Option(`${cfg.character} (uploaded)`, "");
      o.disabled = true; o.selected = true;
      sel.add(o);
    }
    const bsel = $("behavior-select");
    bsel.replaceChildren();
    for (const b of cfg.behaviours) {
      const secs = b.seconds === null ? "forever" : `${b.seconds} s`;
      bsel.add(new Option(`${b.id} — ${b.name} (${secs})`, b.id));
    }
    const study = cfg.study || {};
    $("participant").value = study.participant_id || "";
    $("condition").value = study.condition || "";
    $("study-form").hidden = Boolean(cfg.replay);
    $("time-controls").hidden = !cfg.adjustable_time;
    $("recognizer-note").hidden = cfg.recognizer;
    $("hint").hidden = !cfg.simulated;
  }

  function fmtTime(s) {
    if (s === null || s === undefined) return "—";
    const m = Math.floor(s / 60);
    return `${m}:${(s - m * 60).toFixed(1).padStart(4, "0")}`;
  }

  function why(b) {
    if (!b) return "—";
    const i = b.info || {};
    if (b.role === "creativity") {
      return `creativity: ${i.technique} of ${i.shape} → ${i.answered_with}`;
    }
    if (b.role === "social") return `social [${i.index}] (answer to a touch)`;
    if (i.trigger === "manual") return `${b.role} (Wizard of Oz)`;
    return `${b.role}${i.trigger ? " (" + i.trigger.replace(/_/g, " ") + ")" : ""}`;
  }

  function onState(s) {
    yolo.frames += 1;
    if (s.reset || s.generation !== yolo.generation) {
      yolo.trail = [];
      yolo.generation = s.generation;
      $("events").replaceChildren();
    }
    for (const p of s.trail) yolo.trail.push(p);
    yolo.state = s;
    const emitted = s.light.emitted;
    document.documentElement.dataset.light = emitted;
    if (emitted === "#ffffff" && yolo.touchDownAt !== null && yolo.whiteAt === null) {
      yolo.whiteAt = performance.now();
    }
    $("character-name").textContent = s.character;
    const paused = s.paused && s.status === "running" ? " (paused)" : "";
    $("status").textContent = s.status === "ended" ? `ended: ${s.end_reason}` : s.status + paused;
    $("status").dataset.status = s.status;
    $("phase").textContent = s.phase.replace(/_/g, " ");
    $("time-left").textContent = fmtTime(s.time_left);
    $("session-time").textContent = fmtTime(s.t);
    const total = s.story_time + s.time_left;
    $("story-bar").style.width = total > 0 ? `${(100 * s.story_time) / total}%` : "0";
    const b = s.behavior;
    $("behavior-name").textContent = b ? b.name : "—";
    $("behavior-name").dataset.role = b ? b.role : "";
    $("behavior-why").textContent = why(b);
    $("light-swatch").style.background = emitted;
    $("light-text").textContent = s.light.brightness > 0 ? `${s.light.color} × ${Math.round(s.light.brightness)}` : "off";
    $("touched").textContent = s.held ? "yes" : "no";
    $("wheels").textContent = s.wheels.every((w) => w === 0)
      ? "stopped"
      : s.wheels.map((w) => `${Math.round(w * 100)}%`).join(" ");
    $("optical").textContent = `${s.sensors.motion[0]}, ${s.sensors.motion[1]} counts`;
    if (s.shape) {
      $("shape").textContent = s.shape.shape;
      $("confidence").textContent = s.shape.confidence === null ? "—" : `${Math.round(s.shape.confidence * 100)} %`;
    } else {
      $("shape").textContent = "none yet";
      $("confidence").textContent = "—";
    }
    for (const btn of document.querySelectorAll("button.speed")) {
      btn.setAttribute("aria-pressed", String(Number(btn.dataset.speed) === s.speed));
    }
    $("pause").setAttribute("aria-pressed", String(s.paused));
    $("pause").textContent = s.paused ? "Resume" : "Pause";
    $("end").disabled = s.status !== "running";
    if (s.events.length) addEvents(s.events);
  }

  function addEvents(events) {
    const list = $("events");
    for (const e of events) {
      const li = document.createElement("li");
      li.textContent = e.text;
      li.dataset.type = e.type;
      list.prepend(li);
    }
    while (list.children.length > 300) list.lastChild.remove();
  }

  function showMessage(text) {
    const m = $("message");
    m.textContent = text;
    m.hidden = false;
    clearTimeout(showMessage.timer);
    showMessage.timer = setTimeout(() => { m.hidden = true; }, 6000);
  }

  function onError(msg) {
    yolo.errors.push(msg);
    if (msg.request === "upload") {
      $("upload-error").textContent = msg.message;
      $("upload-error").hidden = false;
      $("upload-ok").hidden = true;
    } else {
      showMessage(msg.message);
    }
  }

  function onOk(msg) {
    if (msg.request === "upload") {
      $("upload-error").hidden = true;
      $("upload-ok").textContent = `loaded ${msg.character}`;
      $("upload-ok").hidden = false;
    }
  }

  // ---- the mat ------------------------------------------------------------------------
  const canvas = $("mat");
  const ctx = canvas.getContext("2d");

  function resize() {
    const r = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.round(r.width * dpr);
    canvas.height = Math.round(r.height * dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    yolo.scale = Math.min(r.width / VIEW_W, r.height / VIEW_H);
  }

  function toScreen(x, y) {
    const r = canvas.getBoundingClientRect();
    return [r.width / 2 + (x - yolo.center.x) * yolo.scale, r.height / 2 - (y - yolo.center.y) * yolo.scale];
  }

  function robotPos() {
    const s = yolo.state;
    return s && s.robot ? s.robot : { x: 0, y: 0 };
  }

  // Where the robot is in page coordinates (tests and the benchmark press there).
  yolo.robotClientPos = () => {
    const r = canvas.getBoundingClientRect();
    const p = robotPos();
    const [sx, sy] = toScreen(p.x, p.y);
    return { x: r.left + sx, y: r.top + sy, radius: robotRadiusPx() };
  };

  function robotRadiusPx() {
    const d = yolo.config ? yolo.config.robot_diameter : 0.12;
    return (d / 2) * yolo.scale;
  }

  function follow() {
    const p = robotPos();
    const hx = VIEW_W / 2 - 0.2;
    const hy = VIEW_H / 2 - 0.2;
    if (Math.abs(p.x - yolo.center.x) > hx || Math.abs(p.y - yolo.center.y) > hy) {
      yolo.center = { x: p.x, y: p.y };
    }
  }

  function draw() {
    const r = canvas.getBoundingClientRect();
    if (Math.round(r.width * (window.devicePixelRatio || 1)) !== canvas.width) resize();
    if (!yolo.holding) follow();
    ctx.clearRect(0, 0, r.width, r.height);
    ctx.fillStyle = "#e9e3d3";
    ctx.fillRect(0, 0, r.width, r.height);
    // grid every 10 cm, stronger every metre
    const step = 0.1;
    const x0 = yolo.center.x - r.width / 2 / yolo.scale;
    const y0 = yolo.center.y - r.height / 2 / yolo.scale;
    for (let i = Math.floor(x0 / step); i * step < x0 + r.width / yolo.scale; i++) {
      const [sx] = toScreen(i * step, 0);
      ctx.strokeStyle = i % 10 === 0 ? "#cbbf9f" : "#ddd4bd";
      ctx.beginPath(); ctx.moveTo(sx, 0); ctx.lineTo(sx, r.height); ctx.stroke();
    }
    for (let j = Math.floor(y0 / step); j * step < y0 + r.height / yolo.scale; j++) {
      const [, sy] = toScreen(0, j * step);
      ctx.strokeStyle = j % 10 === 0 ? "#cbbf9f" : "#ddd4bd";
      ctx.beginPath(); ctx.moveTo(0, sy); ctx.lineTo(r.width, sy); ctx.stroke();
    }
    // the trail
    if (yolo.trail.length > 1) {
      ctx.strokeStyle = "rgba(107, 63, 160, 0.75)";
      ctx.lineWidth = 2.5;
      ctx.lineJoin = "round";
      ctx.beginPath();
      const [ax, ay] = toScreen(yolo.trail[0][0], yolo.trail[0][1]);
      ctx.moveTo(ax, ay);
      for (const [x, y] of yolo.trail) {
        const [sx, sy] = toScreen(x, y);
        ctx.lineTo(sx, sy);
      }
      ctx.stroke();
      ctx.lineWidth = 1;
    }
    // the robot, to scale, glowing in its light
    const p = robotPos();
    const [sx, sy] = toScreen(p.x, p.y);
    const rad = robotRadiusPx();
    const s = yolo.state;
    const light = s ? s.light.emitted : "#000000";
    const level = s ? s.light.brightness / 255 : 0;
    if (level > 0 && light !== "#000000") {
      const g = ctx.createRadialGradient(sx, sy, rad * 0.5, sx, sy, rad * 3.2);
      g.addColorStop(0, light);
      g.addColorStop(1, "rgba(0,0,0,0)");
      ctx.globalAlpha = 0.25 + 0.6 * level;
      ctx.fillStyle = g;
      ctx.beginPath(); ctx.arc(sx, sy, rad * 3.2, 0, Math.PI * 2); ctx.fill();
      ctx.globalAlpha = 1;
    }
    ctx.fillStyle = "#3a3548";
    ctx.beginPath(); ctx.arc(sx, sy, rad, 0, Math.PI * 2); ctx.fill();
    ctx.fillStyle = light === "#000000" ? "#55506a" : light;
    ctx.beginPath(); ctx.arc(sx, sy, rad * 0.62, 0, Math.PI * 2); ctx.fill();
    if (s && s.held) {
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 3;
      ctx.beginPath(); ctx.arc(sx, sy, rad + 4, 0, Math.PI * 2); ctx.stroke();
      ctx.lineWidth = 1;
    }
    // scale bar
    ctx.fillStyle = "#6d6450";
    ctx.fillRect(16, r.height - 40, yolo.scale * 0.5, 4);
    ctx.font = "12px system-ui";
    ctx.fillText("50 cm", 16, r.height - 46);
    flushMove();
    requestAnimationFrame(draw);
  }

  // ---- the child's hand -----------------------------------------------------------------
  let pending = { x: 0, y: 0 };
  let last = null;

  function flushMove() {
    if (!yolo.holding || (pending.x === 0 && pending.y === 0) || !yolo.config) return;
    const cpm = yolo.config.counts_per_metre;
    const max = yolo.config.max_move_counts;
    let dx = (pending.x / yolo.scale) * cpm;
    let dy = (-pending.y / yolo.scale) * cpm;
    pending = { x: 0, y: 0 };
    while (dx !== 0 || dy !== 0) {
      const cx = Math.max(-max, Math.min(max, dx));
      const cy = Math.max(-max, Math.min(max, dy));
      send({ type: "move", dx: cx, dy: cy });
      dx -= cx; dy -= cy;
    }
  }

  canvas.addEventListener("pointerdown", (ev) => {
    if (!yolo.config || !yolo.config.simulated) return;
    const r = canvas.getBoundingClientRect();
    const p = robotPos();
    const [sx, sy] = toScreen(p.x, p.y);
    const grab = Math.max(robotRadiusPx() * 1.3, 22);
    if (Math.hypot(ev.clientX - r.left - sx, ev.clientY - r.top - sy) > grab) return;
    ev.preventDefault();
    canvas.setPointerCapture(ev.pointerId);
    yolo.holding = true;
    yolo.touchDownAt = performance.now();
    yolo.whiteAt = null;
    last = { x: ev.clientX, y: ev.clientY };
    pending = { x: 0, y: 0 };
    canvas.classList.add("holding");
    send({ type: "hold" });
  });

  canvas.addEventListener("pointermove", (ev) => {
    if (!yolo.holding || !last) return;
    pending.x += ev.clientX - last.x;
    pending.y += ev.clientY - last.y;
    last = { x: ev.clientX, y: ev.clientY };
  });

  function release() {
    if (!yolo.holding) return;
    flushMove();
    yolo.holding = false;
    last = null;
    canvas.classList.remove("holding");
    send({ type: "release" });
  }
  canvas.addEventListener("pointerup", release);
  canvas.addEventListener("pointercancel", release);
  canvas.addEventListener("lostpointercapture", release);

  // ---- controls -------------------------------------------------------------------------
  $("stop").addEventListener("click", () => {
    if (!send({ type: "stop" })) {
      fetch(`api/stop${location.search}`, { method: "POST" }).catch(() => showMessage("STOP could not reach the robot"));
    }
  });
  $("start").addEventListener("click", () => send({ type: "start" }));
  $("study-form").addEventListener("submit", (ev) => {
    ev.preventDefault();  // codes only: the server refuses anything that may be a name
    send({ type: "study", participant: $("participant").value.trim(), condition: $("condition").value.trim() });
  });
  $("end").addEventListener("click", () => send({ type: "stop" }));
  $("character-select").addEventListener("change", (ev) => {
    if (ev.target.value) send({ type: "character", name: ev.target.value });
  });
  $("upload").addEventListener("change", async (ev) => {
    const file = ev.target.files[0];
    ev.target.value = "";
    if (!file) return;
    const max = yolo.config ? yolo.config.max_upload_bytes : 65536;
    if (file.size > max) {
      onError({ request: "upload", message: `${file.name}: the file is larger than ${max / 1024} KiB` });
      return;
    }
    send({ type: "upload", filename: file.name.slice(0, 100), text: await file.text() });
  });
  for (const btn of document.querySelectorAll("button.speed")) {
    btn.addEventListener("click", () => send({ type: "speed", value: Number(btn.dataset.speed) }));
  }
  $("pause").addEventListener("click", () => send({ type: "pause", paused: !(yolo.state && yolo.state.paused) }));
  $("play").addEventListener("click", () => {
    const id = $("behavior-select").value;
    if (id) send({ type: "play", behavior: id });
  });
  $("download").href = `api/log${location.search}`;

  window.addEventListener("resize", resize);
  resize();
  connect();
  requestAnimationFrame(draw);
})();

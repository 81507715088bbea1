// The YOLO panel page: draws the play mat from the state stream and sends the child's hand.
// Plain JavaScript, no build step. Everything shown from the server goes through textContent.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const VIEW_W = 3.0; // metres of mat across the canvas at most, at the starting zoom
  const VIEW_H = 2.0;
  const START_PX = 44; // the robot's size at the starting zoom: it reads across a table
  const FINGER_PX = 48; // the robot's least size on a touch screen: above the 44 px touch target
  const TRAIL_FADE_S = 60; // session seconds for a trail point to fade to its faintest
  const TRAIL_MAX = 20000;
  const EVENTS_KEPT = 2000; // records kept to redraw the card when the view changes
  const KEY_STEP_M = 0.01; // one arrow press drags the robot 1 cm (5 cm with Shift)

  const yolo = {
    state: null, config: null, ws: null, trail: [], events: [], generation: -1,
    touchDownAt: null, whiteAt: null, frames: 0, errors: [],
    center: { x: 0, y: 0 }, scale: 100, zoom: 1, holding: false, holdBy: null,
    heading: Math.PI / 2, draws: 0, drawn: null, said: null,
  };
  window.yolo = yolo;
  // One name for each action: the page's own buttons say it (index.html), the mat's
  // message and the hint repeat it.
  const START_WORDS = $("start").textContent;
  const STOP_TITLE = $("stop").title;
  const touchScreen = () => window.matchMedia("(pointer: coarse)").matches || navigator.maxTouchPoints > 0;

  // ---- plain words: words.js, shared with the classroom page (the log's names stay in
  // the tooltips and the researcher view) ------------------------------------------------
  const { PHASE, ROLE, shapeName, aShape, doingWords, technical, statusWords } = window.yoloWords;

  function lightWords(light) {
    const v = light.brightness;
    if (!(v > 0) || light.emitted === "#000000") return "off";
    const words = v >= 200 ? "bright" : v >= 100 ? "medium" : "dim";
    return document.body.classList.contains("researcher") ? `${light.color} × ${Math.round(v)}` : words;
  }

  function behaviourOption(b) {
    const secs = b.seconds === null ? "until stopped" : `${b.seconds} s`;
    let words = ROLE[b.id] ? ROLE[b.id].split(":")[0] : b.id;
    const social = /^social\.(\d+)$/.exec(b.id);
    const answer = /^(\w+)\.(\w+)$/.exec(b.id);
    if (social) words = `Friendly move ${Number(social[1]) + 1}`;
    else if (answer && PHASE[answer[1]]) words = `${PHASE[answer[1]].split(" (")[0]}: answer to ${aShape(answer[2])}`;
    const o = new Option(`${words} (${secs})`, b.id);
    o.title = `${b.id}: ${b.name}`;
    return o;
  }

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
    for (const b of cfg.behaviours) bsel.add(behaviourOption(b));
    const study = cfg.study || {};
    $("participant").value = study.participant_id || "";
    $("condition").value = study.condition || "";
    $("consent-date").value = study.consent_date || "";
    $("assent").value = study.assent || "";
    $("age").value = study.age_years ?? study.age_band ?? "";
    const codes = [study.participant_id, study.condition].filter(Boolean);
    $("study-summary").textContent = codes.length ? codes.join(" · ") : "none";
    $("study").hidden = Boolean(cfg.replay);
    // A replay can only be watched: none of the controls that steer a live session.
    for (const el of document.querySelectorAll(".live-only")) el.hidden = Boolean(cfg.replay);
    $("replay-note").hidden = !cfg.replay;
    $("stop").title = cfg.replay ? "End the replay" : STOP_TITLE;
    $("start").textContent = cfg.replay ? "Replay from the start" : START_WORDS;
    $("time-controls").hidden = !cfg.adjustable_time;
    updateRecognizerNote();
    document.body.classList.toggle("real-robot", !cfg.simulated && !cfg.replay);
    $("mat-tools").hidden = false;
    $("clear-trail").hidden = !cfg.simulated;
    $("legend").hidden = !cfg.simulated;
    resize();
    redraw();
    updateHint();
  }

  /** "No recogniser" only where it is true: a live session without one, and no shape
   * shown (a replay shows the shapes its log recorded, whatever is installed here). */
  function updateRecognizerNote() {
    const cfg = yolo.config;
    const shown = Boolean(yolo.state && yolo.state.shape);
    $("recognizer-note").hidden = !cfg || Boolean(cfg.recognizer) || Boolean(cfg.replay) || shown;
  }

  // Whole seconds: a clock in tenths repaints the page ten times a second for nobody
  // (the log keeps the exact times).
  function fmtTime(s) {
    if (s === null || s === undefined) return "—";
    const whole = Math.floor(s);
    return `${Math.floor(whole / 60)}:${String(whole % 60).padStart(2, "0")}`;
  }

  // A state comes every tick: the page touches only what changed (a text set to itself
  // still costs a layout and a paint, 50 times a second).
  function setText(el, text) {
    if (el.textContent !== text) el.textContent = text;
  }
  function setAttr(el, name, value) {
    if (el.getAttribute(name) !== value) el.setAttribute(name, value);
  }
  const styleSet = new WeakMap();
  function setStyle(el, prop, value) {
    const set = styleSet.get(el) || {};
    if (set[prop] === value) return;
    el.style[prop] = value;
    styleSet.set(el, { ...set, [prop]: value });
  }

  function onState(s) {
    yolo.frames += 1;
    const was = yolo.state ? yolo.state.status : null;
    const key = drawKey(s);
    if (key !== yolo.drawn || s.trail.length || s.reset || s.generation !== yolo.generation) {
      yolo.drawn = key;
      redraw();
    }
    track(s.robot);
    if (s.reset || s.generation !== yolo.generation) {
      yolo.trail = [];
      yolo.generation = s.generation;
      yolo.events = [];
      loadSessions();
      $("events").replaceChildren();
    }
    for (const p of s.trail) yolo.trail.push(p);
    if (yolo.trail.length > TRAIL_MAX) yolo.trail.splice(0, yolo.trail.length - TRAIL_MAX);
    yolo.state = s;
    const emitted = s.light.emitted;
    setAttr(document.documentElement, "data-light", emitted);
    if (emitted === "#ffffff" && yolo.touchDownAt !== null && yolo.whiteAt === null) {
      yolo.whiteAt = performance.now();
    }
    setText($("character-name"), s.character);
    const st = $("status");
    setText(st, statusWords(s));
    setAttr(st, "title", s.status === "ended" ? `ended: ${s.end_reason}` : s.status + (s.paused ? " (paused)" : ""));
    setAttr(st, "data-status", s.status);
    setAttr(st, "data-reason", s.end_reason || "");
    if (was !== s.status) loadSessions(); // one has ended, or begun
    const finished = s.status === "ended" && s.end_reason === "story_end";
    setText($("phase"), finished ? "the end" : PHASE[s.phase] || s.phase.replace(/_/g, " "));
    setAttr($("phase"), "title", s.phase);
    setText($("time-left"), fmtTime(s.time_left));
    setText($("session-time"), fmtTime(s.t));
    const total = s.story_time + s.time_left;
    setStyle($("story-bar"), "width", total > 0 ? `${((100 * s.story_time) / total).toFixed(1)}%` : "0");
    if (s.events.length) addEvents(s.events);
    const b = s.behavior;
    const name = $("behavior-name");
    // a friendly answer says why it was not a shape (its behaviour_start's words)
    const why = b && b.role === "social" && yolo.said && yolo.said.id === b.id ? yolo.said.words : null;
    setText(name, why || doingWords(b));
    setAttr(name, "title", technical(b));
    setAttr(name, "data-role", b ? b.role : "");
    setText($("behavior-why"), technical(b) || "—");
    const seen = lampRgb(s.light); // as the mat draws it: "bright" is never a black dot
    setStyle($("light-swatch"), "background", seen ? `rgb(${seen.join(",")})` : "#000000");
    const lt = $("light-text");
    setText(lt, lightWords(s.light));
    setAttr(lt, "title", `${s.light.color} × ${Math.round(s.light.brightness)} (emitted ${emitted})`);
    setText($("touched"), s.held ? "yes" : "no");
    setAttr($("mat-box"), "data-held", String(Boolean(s.held)));
    setText($("wheels"), s.wheels.every((w) => w === 0)
      ? "stopped"
      : s.wheels.map((w) => `${Math.round(w * 100)}%`).join(" "));
    setText($("optical"), `${s.sensors.motion[0]}, ${s.sensors.motion[1]} counts`);
    updateRecognizerNote();
    if (s.shape) {
      // while held (gesture recognition) the shape so far is provisional: the answer
      // comes at the release
      const provisional = Boolean(s.shape.provisional);
      setText($("shape"), shapeName(s.shape.shape) + (provisional ? " (so far)" : ""));
      setAttr($("shape"), "title", s.shape.shape + (provisional ? " (provisional: the answer comes when you let go)" : ""));
      setAttr($("shape"), "data-provisional", String(provisional));
      setAttr($("shape"), "data-shape", s.shape.shape);
      setText($("confidence"), s.shape.confidence === null ? "—" : `${Math.round(s.shape.confidence * 100)} %`);
    } else {
      setText($("shape"), "none yet");
      setAttr($("shape"), "title", "");
      setAttr($("shape"), "data-provisional", "false");
      setAttr($("shape"), "data-shape", "");
      setText($("confidence"), "—");
    }
    for (const btn of document.querySelectorAll("button.speed")) {
      setAttr(btn, "aria-pressed", String(Number(btn.dataset.speed) === s.speed));
    }
    setAttr($("pause"), "aria-pressed", String(s.paused));
    setText($("pause"), s.paused ? "Resume" : "Pause");
    $("end").disabled = s.status !== "running";
    // A message on the mat goes once what it asked for is done.
    if (matReason === "ended" && s.status === "running") hideMat();
    if (matReason === "paused" && !(s.paused && s.status === "running")) hideMat();
    updateHint();
  }

  // ---- the events card: one plain line per thing for families (the server's `words`,
  // null for what they need not see), repeats folded; the log's own lines for researchers.
  const EVENTS_SHOWN = 300;
  const researcherView = () => document.body.classList.contains("researcher");

  // The server words every record (wording.py: the one place); null: not for families.
  const familyWords = (e) => e.words ?? null;

  function eventItem(e, text) {
    const li = document.createElement("li");
    li.dataset.type = e.type;
    if (researcherView()) {
      li.textContent = e.text;
      return li;
    }
    const stamp = document.createElement("span");
    stamp.className = "when";
    stamp.textContent = fmtTime(e.t);
    const words = document.createElement("span");
    words.className = "words";
    words.textContent = text;
    li.dataset.words = text;
    li.dataset.count = "1";
    li.append(stamp, " ", words);
    return li;
  }

  function showEvent(list, e) {
    if (researcherView()) { list.prepend(eventItem(e, e.text)); return; }
    const text = familyWords(e);
    if (!text) return;
    const top = list.firstElementChild;
    if (top && top.dataset.words === text) {
      const n = Number(top.dataset.count) + 1;
      top.dataset.count = String(n);
      top.querySelector(".words").textContent = `${text} ×${n}`;
      return;
    }
    list.prepend(eventItem(e, text));
  }

  function addEvents(events) {
    const list = $("events");
    for (const e of events) {
      yolo.events.push(e);
      if (e.type === "behavior_start") yolo.said = { id: e.id, words: familyWords(e) };
      showEvent(list, e);
    }
    if (yolo.events.length > EVENTS_KEPT) yolo.events.splice(0, yolo.events.length - EVENTS_KEPT);
    while (list.children.length > EVENTS_SHOWN) list.lastChild.remove();
  }

  function redrawEvents() {
    const list = $("events");
    list.replaceChildren();
    for (const e of yolo.events) showEvent(list, e);
    while (list.children.length > EVENTS_SHOWN) list.lastChild.remove();
  }

  // ---- every session of this run, each log one link away (GET api/sessions); a server
  // without the list hides it.
  const clock = (iso) => (iso ? new Date(iso).toLocaleTimeString([], { hour: "2-digit", minute: "2-digit" }) : "now");
  async function loadSessions() {
    let sessions;
    try {
      const r = await fetch(`api/sessions${location.search}`);
      if (!r.ok) throw new Error(String(r.status));
      sessions = await r.json();
    } catch {
      $("sessions").hidden = true;
      return;
    }
    const items = sessions.slice().reverse().map((k) => {
      const li = document.createElement("li");
      const a = document.createElement("a");
      a.href = k.download + location.search;
      a.download = `yolo-${String(k.character).toLowerCase()}-${k.id}.jsonl`;
      // the list is fetched when a session begins or ends: a count of the one playing
      // would stand still, so it says it is playing instead
      a.textContent = k.ended ? `${k.character}, ${clock(k.started)}–${clock(k.ended)}` : `${k.character}, playing now`;
      if (k.ended) li.append(a, ` (${k.events} event${k.events === 1 ? "" : "s"})`);
      else li.append(a);
      li.dataset.id = k.id;
      return li;
    });
    $("session-list").replaceChildren(...items);
    $("session-count").textContent = String(items.length);
    $("sessions").hidden = Boolean(yolo.config && yolo.config.replay) || !items.length;
  }

  let messageRequest = null;
  function showMessage(text, request) {
    const m = $("message");
    m.textContent = text;
    m.hidden = false;
    messageRequest = request || null;
    clearTimeout(showMessage.timer);
    showMessage.timer = setTimeout(() => { m.hidden = true; }, 8000);
  }

  function flash(el, text, seconds) {
    el.textContent = text;
    el.hidden = false;
    clearTimeout(el.timer);
    el.timer = setTimeout(() => { el.hidden = true; }, seconds * 1000);
  }

  const HAND = ["hold", "move", "release"];
  function onError(msg) {
    yolo.errors.push(msg);
    if (msg.request === "upload") {
      $("upload-error").textContent = msg.message;
      $("upload-error").hidden = false;
      $("upload-ok").hidden = true;
    } else if (msg.request === "study") {
      $("study").open = true;
      $("study-error").textContent = msg.message;
      $("study-error").hidden = false;
      $("study-ok").hidden = true;
    } else if (HAND.includes(msg.request)) {
      if (msg.request === "hold" || !matReason) {
        const ended = /no session is running/.test(msg.message);
        showMat(ended ? "No story is running now." : msg.message, ended ? "start" : null, "error");
      }
    } else {
      showMessage(msg.message, msg.request);
    }
  }

  let pendingStudy = null;
  function onOk(msg) {
    if (msg.request && msg.request === messageRequest) $("message").hidden = true;
    if (msg.request === "upload") {
      $("upload-error").hidden = true;
      flash($("upload-ok"), `Loaded ${msg.character}: a new story started with it.`, 10);
    } else if (msg.request === "character") {
      $("upload-error").hidden = true;
    } else if (msg.request === "study") {
      $("study-error").hidden = true;
      const p = pendingStudy || { participant: "", condition: "" };
      const codes = [`participant ${p.participant || "none"}`, `condition ${p.condition || "none"}`];
      flash($("study-ok"), `Codes set (${codes.join(", ")}): a new story started with them.`, 10);
    }
  }

  // ---- messages on the mat, where the finger is ----------------------------------------
  let matReason = null;
  function showMat(text, action, reason) {
    clearTimeout(showMat.timer);
    if (reason === "error") showMat.timer = setTimeout(() => { if (matReason === "error") hideMat(); }, 8000);
    $("mat-message-text").textContent = text;
    const btn = $("mat-action");
    btn.hidden = !action;
    btn.dataset.action = action || "";
    btn.textContent = action === "start" ? START_WORDS : action === "resume" ? "Resume" : "";
    $("mat-message").hidden = false;
    matReason = reason;
    placeMat();
  }
  // Never over the robot: the finger that pressed it is still there, and the click that ends
  // its tap would land on the message's button (a Start or Resume nobody meant).
  function placeMat() {
    const m = $("mat-message");
    if (m.hidden) return;
    const box = $("mat-box").getBoundingClientRect();
    const p = yolo.robotClientPos();
    const ry = p.y - box.top;
    const h = m.offsetHeight;
    const gap = Math.max(p.radius * 1.3, 30) + 8;
    let top = ry - gap - h; // above the finger, where it is seen
    if (top < 56) top = ry + gap + h <= box.height - 4 ? ry + gap : Math.max(4, top);
    m.style.top = `${Math.round(top)}px`;
  }
  function hideMat() {
    $("mat-message").hidden = true;
    matReason = null;
  }
  $("mat-action").addEventListener("click", () => {
    const action = $("mat-action").dataset.action;
    if (action === "start") send({ type: "start" });
    else if (action === "resume") send({ type: "pause", paused: false });
    hideMat();
    canvas.focus({ preventScroll: true });
  });

  // Why a touch cannot happen now (null: it can).
  function cannotTouch() {
    const s = yolo.state;
    if (!s) return null;
    if (s.status !== "running") {
      const words = s.status === "ended" && s.end_reason === "story_end"
        ? "The story is finished." : s.status === "ended" ? "The robot was stopped." : "No story is running.";
      showMat(`${words} To play again: ${START_WORDS}.`, "start", "ended");
      return "ended";
    }
    if (s.paused) {
      showMat("Paused: the robot cannot feel touches now. Press Resume to go on.", "resume", "paused");
      return "paused";
    }
    return null;
  }

  function updateHint() {
    const h = $("hint");
    const cfg = yolo.config;
    const s = yolo.state;
    h.hidden = !cfg || !cfg.simulated;
    const finger = touchScreen();
    let text = finger
      ? "Press and hold the robot with your finger to touch it; slide your finger to move it; lift it to let go."
      : "Press and hold the robot to touch it; drag while holding to move it; let go to release. Keyboard: focus the mat, hold Space, arrow keys drag.";
    let strong = false;
    if (s && s.status !== "running") {
      const what = s.status === "ended" && s.end_reason === "story_end" ? "The story is finished"
        : s.status === "ended" ? "The robot was stopped" : "No story is running";
      text = `${what}: to play again, press “${START_WORDS}” (on the mat, or in Controls).`;
      strong = true;
    } else if (s && s.paused) {
      text = "Paused: touches wait until you press Resume.";
      strong = true;
    } else if (yolo.holding) {
      text = yolo.holdBy === "key"
        ? "Holding the robot: arrow keys drag it (Shift: further), let go of Space to release."
        : finger ? "Holding the robot: slide your finger to move it, lift it to let go."
          : "Holding the robot: drag to move it, let go to release.";
      strong = true;
    }
    if (h.textContent !== text) h.textContent = text;
    h.classList.toggle("strong", strong);
  }

  // ---- the mat ------------------------------------------------------------------------
  const canvas = $("mat");
  const ctx = canvas.getContext("2d");

  // The starting zoom shows as much of the mat as fits, but never a robot smaller than
  // START_PX: the scale is one number, so the grid and the scale bar stay true.
  function fitScale(r) {
    const d = yolo.config ? yolo.config.robot_diameter : 0.12;
    const fit = Math.max(Math.min(r.width / VIEW_W, r.height / VIEW_H), START_PX / d);
    const floor = touchScreen() ? FINGER_PX / d : 0;
    return { fit: Math.max(fit, floor), floor };
  }

  function resize() {
    const r = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.round(r.width * dpr);
    canvas.height = Math.round(r.height * dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const { fit, floor } = fitScale(r);
    yolo.scale = Math.max(fit * yolo.zoom, floor);
    $("zoom-out").disabled = yolo.scale <= floor * 1.001 || yolo.zoom <= 0.5;
    $("zoom-in").disabled = yolo.zoom >= 4;
  }

  function zoomBy(f) {
    yolo.zoom = Math.min(4, Math.max(0.5, yolo.zoom * f));
    const r = canvas.getBoundingClientRect();
    const { fit, floor } = fitScale(r);
    if (fit * yolo.zoom < floor) yolo.zoom = floor / fit;
    resize();
    redraw();
  }
  $("zoom-in").addEventListener("click", () => zoomBy(1.25));
  $("zoom-out").addEventListener("click", () => zoomBy(0.8));
  $("clear-trail").addEventListener("click", () => { yolo.trail = []; redraw(); });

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

  // The view follows the robot: when it leaves the middle of the view, pan smoothly to it.
  let panning = false;
  yolo.gliding = () => panning; // tests press the robot once the view stands still
  function follow(r) {
    const p = robotPos();
    const hx = r.width / 2 / yolo.scale;
    const hy = r.height / 2 / yolo.scale;
    const dx = p.x - yolo.center.x;
    const dy = p.y - yolo.center.y;
    if (Math.abs(dx) > hx * 0.6 || Math.abs(dy) > hy * 0.6) panning = true;
    if (!panning) return;
    if (Math.hypot(dx, dy) < 0.005 || Math.abs(dx) > hx * 3 || Math.abs(dy) > hy * 3) {
      yolo.center = { x: p.x, y: p.y }; // arrived, or too far to glide
      panning = false;
      return;
    }
    yolo.center = { x: yolo.center.x + dx * 0.2, y: yolo.center.y + dy * 0.2 };
  }

  // A scale bar of a round length, at most about 120 px long.
  function scaleBar() {
    const lengths = [1, 0.5, 0.2, 0.1, 0.05];
    const m = lengths.find((l) => l * yolo.scale <= 120) || 0.05;
    return { metres: m, px: m * yolo.scale, label: m >= 1 ? `${m} m` : `${Math.round(m * 100)} cm` };
  }
  yolo.scaleBar = scaleBar;
  yolo.scaleBarRect = () => {
    const r = canvas.getBoundingClientRect();
    const bar = scaleBar();
    return { left: r.left + 12, right: r.left + 12 + Math.max(bar.px, 40), top: r.bottom - 34, bottom: r.bottom - 10 };
  };

  function drawTrail() {
    const t = yolo.state ? yolo.state.t : 0;
    const pts = yolo.trail;
    if (pts.length < 2) return;
    ctx.lineWidth = 3;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    // Runs of points with the same hand and fade level are drawn as one path.
    let i = 1;
    while (i < pts.length) {
      const hand = pts[i][3] === 1;
      const level = fade(t, pts[i][2]);
      ctx.strokeStyle = hand ? "#d9480f" : "#1864ab";
      ctx.globalAlpha = level;
      ctx.beginPath();
      const [ax, ay] = toScreen(pts[i - 1][0], pts[i - 1][1]);
      ctx.moveTo(ax, ay);
      while (i < pts.length && (pts[i][3] === 1) === hand && fade(t, pts[i][2]) === level) {
        const [sx, sy] = toScreen(pts[i][0], pts[i][1]);
        ctx.lineTo(sx, sy);
        i++;
      }
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    ctx.lineWidth = 1;
  }
  // While a pointer drags the robot the view does not glide (the robot stays under the
  // finger), but it scrolls as soon as the robot would leave it: the robot and its HELD tag
  // stay in view however far the drag goes, off the mat and off the page.
  function keepInView(r) {
    const p = robotPos();
    const margin = robotRadiusPx() + 40; // the HELD tag sits above the robot
    const hx = Math.max(0, r.width / 2 - margin) / yolo.scale;
    const hy = Math.max(0, r.height / 2 - margin) / yolo.scale;
    const c = yolo.center;
    yolo.center = {
      x: Math.min(Math.max(c.x, p.x - hx), p.x + hx),
      y: Math.min(Math.max(c.y, p.y - hy), p.y + hy),
    };
  }

  yolo.trailAlpha = (age) => fade(age, 0);
  function fade(now, t) {
    if (t === undefined) return 0.8;
    const age = Math.max(0, now - t);
    return Math.max(0.15, Math.round(10 * (1 - age / TRAIL_FADE_S)) / 10);
  }

  function draw() {
    const r = canvas.getBoundingClientRect();
    if (Math.round(r.width * (window.devicePixelRatio || 1)) !== canvas.width ||
        Math.round(r.height * (window.devicePixelRatio || 1)) !== canvas.height) resize();
    if (yolo.holding && yolo.holdBy === "pointer") keepInView(r);
    else follow(r);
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
    drawTrail();
    const p = robotPos();
    const [sx, sy] = toScreen(p.x, p.y);
    const rad = robotRadiusPx();
    const s = yolo.state;
    yolo.drawnLight = s ? s.light : null; // what the canvas shows (tests read both)
    drawRobot(sx, sy, rad, yolo.drawnLight, Boolean(s && s.held));
    // scale bar, bottom left
    const bar = scaleBar();
    ctx.fillStyle = "#6d6450";
    ctx.fillRect(12, r.height - 14, bar.px, 4);
    ctx.font = "12px system-ui";
    ctx.fillText(bar.label, 12, r.height - 20);
    flushMove();
    if (panning) redraw(); // the glide goes on: the only drawing nothing new asked for
  }

  // The light as a person sees it: the LED's own hue, at the lightness the eye gives its
  // intensity (a cube root, as CIE L*): a white LED at half power looks white, not grey, a
  // purple one purple, not black; one fading in starts dark. Null: the light is off.
  function lampRgb(light) {
    if (!light || light.emitted === "#000000") return null;
    const channels = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
    const hue = channels(light.color);
    const top = Math.max(...hue);
    const intensity = Math.max(...channels(light.emitted)) / 255;
    if (!(top > 0) || !(intensity > 0)) return null;
    const seen = Math.min(1, 1.6 * Math.cbrt(intensity) - 0.2);
    return hue.map((c) => Math.round((c * 255 * seen) / top));
  }
  yolo.lampRgb = () => lampRgb(yolo.state && yolo.state.light);

  // A toy seen from above: a glow of its own colour on a dimmed patch of mat (so that even
  // white light reads as light on the beige), a dark shell with a soft shadow, a lit dome,
  // and a yellow nose at its front, pointing the way it last went.
  function drawRobot(sx, sy, rad, light, held) {
    const rgb = lampRgb(light);
    const level = rgb ? Math.max(...rgb) / 255 : 0;
    const TAU = Math.PI * 2;
    const disc = (r) => { ctx.beginPath(); ctx.arc(sx, sy, r, 0, TAU); };
    if (rgb) {
      const reach = rad * (1.8 + 1.2 * level);
      const dim = ctx.createRadialGradient(sx, sy, rad, sx, sy, reach * 1.35);
      dim.addColorStop(0, `rgba(43,37,64,${0.6 * level})`); // a faint light dims little
      dim.addColorStop(1, "rgba(43,37,64,0)");
      ctx.fillStyle = dim;
      disc(reach * 1.35); ctx.fill();
      const c = rgb.join(",");
      const glow = ctx.createRadialGradient(sx, sy, rad * 0.9, sx, sy, reach);
      glow.addColorStop(0, `rgba(${c},${0.6 + 0.4 * level})`);
      glow.addColorStop(0.5, `rgba(${c},${0.25 + 0.3 * level})`);
      glow.addColorStop(1, `rgba(${c},0)`);
      ctx.fillStyle = glow;
      disc(reach); ctx.fill();
    }
    if (held) {
      // Held: a thick dark-and-orange double ring and a "held" tag, plain on the beige mat.
      ctx.lineWidth = 5;
      ctx.strokeStyle = "#2b2540";
      disc(rad + 7); ctx.stroke();
      ctx.lineWidth = 4;
      ctx.strokeStyle = "#d9480f";
      disc(rad + 3); ctx.stroke();
      ctx.font = "bold 13px system-ui";
      const label = "HELD";
      const w = ctx.measureText(label).width + 12;
      const ty = Math.max(4, sy - rad - 34);
      ctx.fillStyle = "#d9480f";
      ctx.beginPath(); ctx.roundRect(sx - w / 2, ty, w, 20, 10); ctx.fill();
      ctx.fillStyle = "#fff";
      ctx.textAlign = "center";
      ctx.fillText(label, sx, ty + 15);
      ctx.textAlign = "start";
    }
    ctx.save();
    ctx.shadowColor = "rgba(0,0,0,0.35)";
    ctx.shadowBlur = rad * 0.4;
    ctx.shadowOffsetY = rad * 0.12;
    ctx.fillStyle = "#2b2540";
    disc(rad); ctx.fill();
    ctx.restore();
    ctx.lineWidth = Math.max(1, rad * 0.06);
    ctx.strokeStyle = "#6b6385";
    disc(rad * 0.94); ctx.stroke();
    const dome = ctx.createRadialGradient(sx - rad * 0.2, sy - rad * 0.25, rad * 0.05, sx, sy, rad * 0.72);
    if (rgb) {
      dome.addColorStop(0, `rgb(${rgb.map((v) => Math.round(v + (255 - v) * 0.6)).join(",")})`);
      dome.addColorStop(0.55, `rgb(${rgb.join(",")})`);
    } else {
      dome.addColorStop(0, "#6e688a");
      dome.addColorStop(1, "#3f3a55");
    }
    ctx.fillStyle = dome;
    disc(rad * 0.72); ctx.fill();
    // the nose, over the held ring: it shows the heading whatever else is drawn
    const a = yolo.heading;
    const at = (r, da) => [sx + r * Math.cos(a + da), sy - r * Math.sin(a + da)];
    ctx.fillStyle = "#ffd23f";
    ctx.strokeStyle = "#2b2540";
    ctx.lineWidth = Math.max(1, rad * 0.06);
    ctx.beginPath();
    ctx.moveTo(...at(rad * 1.3, 0));
    ctx.lineTo(...at(rad * 0.78, 0.36));
    ctx.lineTo(...at(rad * 0.78, -0.36));
    ctx.closePath();
    ctx.fill(); ctx.stroke();
    ctx.lineWidth = 1;
  }

  // Drawing only when something changed: a new state that moves, lights or holds the
  // robot, or adds to the trail; a resize, a zoom, a drag, a glide. At rest: nothing.
  let frameAsked = false;
  function redraw() {
    if (frameAsked) return;
    frameAsked = true;
    requestAnimationFrame(() => { frameAsked = false; yolo.draws += 1; draw(); });
  }

  // The way the robot last went (radians, counter-clockwise from +x; it starts facing up).
  let headingFrom = null;
  function track(robot) {
    if (!robot) return;
    if (!headingFrom) { headingFrom = robot; return; }
    const dx = robot.x - headingFrom.x;
    const dy = robot.y - headingFrom.y;
    if (Math.hypot(dx, dy) < 0.004) return; // 4 mm: a direction, not jitter
    yolo.heading = Math.atan2(dy, dx);
    headingFrom = robot;
  }

  function drawKey(s) {
    const r = s.robot || { x: 0, y: 0 };
    // the trail's fade steps every 6 s of session time (fade(): 60 s in ten steps)
    return [r.x, r.y, s.light.color, s.light.brightness, s.light.emitted, s.held,
      Math.floor(s.t / 6)].join(" ");
  }

  // ---- the child's hand: pointer (mouse, finger, pen) or keyboard ------------------------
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

  function hold(by) {
    if (cannotTouch()) {
      // From the keyboard, the button that helps gets the focus: Enter does it.
      if (by === "key" && !$("mat-action").hidden) $("mat-action").focus();
      return false;
    }
    if (!yolo.ws || yolo.ws.readyState !== WebSocket.OPEN) {
      showMat("Not connected to the robot: wait until the header says connected.", null, "error");
      return false;
    }
    hideMat();
    yolo.holding = true;
    yolo.holdBy = by;
    yolo.touchDownAt = performance.now();
    yolo.whiteAt = null;
    pending = { x: 0, y: 0 };
    canvas.classList.add("holding");
    send({ type: "hold" });
    updateHint();
    return true;
  }

  function release() {
    if (!yolo.holding) return;
    flushMove();
    yolo.holding = false;
    yolo.holdBy = null;
    last = null;
    canvas.classList.remove("holding");
    send({ type: "release" });
    updateHint();
  }

  canvas.addEventListener("pointerdown", (ev) => {
    if (!yolo.config || yolo.holding) return;
    const r = canvas.getBoundingClientRect();
    const p = robotPos();
    const [sx, sy] = toScreen(p.x, p.y);
    const grab = Math.max(robotRadiusPx() * 1.3, touchScreen() ? 30 : 22);
    if (Math.hypot(ev.clientX - r.left - sx, ev.clientY - r.top - sy) > grab) return;
    ev.preventDefault();
    if (!yolo.config.simulated) {
      if (!yolo.config.replay) showMat("This page shows the real robot: touch the robot itself.", null, "error");
      return;
    }
    if (!hold("pointer")) return;
    canvas.setPointerCapture(ev.pointerId);
    last = { x: ev.clientX, y: ev.clientY };
  });

  canvas.addEventListener("pointermove", (ev) => {
    if (!yolo.holding || !last) return;
    pending.x += ev.clientX - last.x;
    pending.y += ev.clientY - last.y;
    last = { x: ev.clientX, y: ev.clientY };
    redraw();
  });

  const pointerRelease = () => { if (yolo.holdBy === "pointer") release(); };
  canvas.addEventListener("pointerup", pointerRelease);
  canvas.addEventListener("pointercancel", pointerRelease);
  canvas.addEventListener("lostpointercapture", pointerRelease);

  // Keyboard: Space held on the focused mat is the hand on the robot; arrows drag it.
  const ARROWS = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
  canvas.addEventListener("keydown", (ev) => {
    if (!yolo.config || !yolo.config.simulated) return;
    if (ev.key === " " || ev.code === "Space") {
      ev.preventDefault();
      if (!ev.repeat && !yolo.holding) hold("key");
    } else if (ARROWS[ev.key] && yolo.holding) {
      ev.preventDefault();
      const step = KEY_STEP_M * (ev.shiftKey ? 5 : 1) * yolo.scale;
      pending.x += ARROWS[ev.key][0] * step;
      pending.y += ARROWS[ev.key][1] * step;
      redraw();
    }
  });
  canvas.addEventListener("keyup", (ev) => {
    if ((ev.key === " " || ev.code === "Space") && yolo.holdBy === "key") {
      ev.preventDefault();
      release();
    }
  });
  canvas.addEventListener("blur", () => { if (yolo.holdBy === "key") release(); });

  // ---- controls -------------------------------------------------------------------------
  $("stop").addEventListener("click", () => {
    if (yolo.holding) release();
    if (!send({ type: "stop" })) {
      fetch(`api/stop${location.search}`, { method: "POST" }).catch(() => showMessage("STOP could not reach the robot"));
    }
  });
  $("start").addEventListener("click", () => { hideMat(); send({ type: "start" }); });
  $("study-form").addEventListener("submit", (ev) => {
    ev.preventDefault();  // codes only: the server refuses anything that may be a name
    pendingStudy = { participant: $("participant").value.trim(), condition: $("condition").value.trim(),
      consent_date: $("consent-date").value, assent: $("assent").value, age: $("age").value.trim() };
    send({ type: "study", ...pendingStudy });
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
  const researcher = $("researcher");
  researcher.checked = localStorage.getItem("yolo.researcher") === "1";
  const applyResearcher = () => {
    document.body.classList.toggle("researcher", researcher.checked);
    $("behavior-why").hidden = !researcher.checked;
    localStorage.setItem("yolo.researcher", researcher.checked ? "1" : "0");
    redrawEvents();
  };
  researcher.addEventListener("change", applyResearcher);
  applyResearcher();

  window.addEventListener("resize", placeMat);
  new ResizeObserver(() => { resize(); placeMat(); redraw(); }).observe(canvas);
  resize();
  connect();
  redraw();
})();

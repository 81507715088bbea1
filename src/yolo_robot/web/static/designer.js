// The character designer: a form built from the engine's schema (/api/design/schema), a
// draft that is a character file's data, and every check done by the engine itself
// (/api/design/check). No rule of the engine is written here: ranges, kinds and messages
// all come from the server.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const W = window.yoloWords;
  const STORE = "yolo-designer-draft";
  const ui = {
    schema: null, kinds: {}, draft: { name: "" }, report: null, checking: 0, checkedSeq: 0,
    seq: 0, past: [], future: [], lastEdit: { path: "", at: 0 }, story: null,
  };
  window.designer = ui;  // for tests and the curious

  // -- paths into the draft -------------------------------------------------------------------
  // "general.hello.blink[1].seconds" → ["general", "hello", "blink", 1, "seconds"]
  function keys(path) {
    const out = [];
    for (const part of path.split(".")) {
      const m = part.match(/^([^[]*)((?:\[\d+\])*)$/);
      if (m[1]) out.push(m[1]);
      for (const i of m[2].matchAll(/\[(\d+)\]/g)) out.push(Number(i[1]));
    }
    return out;
  }
  function getAt(path, root = ui.draft) {
    let node = root;
    for (const k of keys(path)) {
      if (node == null || typeof node !== "object") return undefined;
      node = node[k];
    }
    return node;
  }
  function prune(node) {  // drop empty tables, so a cleared field leaves no trace in the file
    if (Array.isArray(node)) return node;
    for (const [k, v] of Object.entries(node)) {
      if (v && typeof v === "object" && !Array.isArray(v)) {
        prune(v);
        if (!Object.keys(v).length) delete node[k];
      }
    }
    return node;
  }
  function setAt(path, value) {
    const ks = keys(path);
    let node = ui.draft;
    ks.slice(0, -1).forEach((k, i) => {
      if (node[k] == null || typeof node[k] !== "object") node[k] = typeof ks[i + 1] === "number" ? [] : {};
      node = node[k];
    });
    const last = ks[ks.length - 1];
    if (value === undefined) {
      if (Array.isArray(node)) node.splice(last, 1); else delete node[last];
    } else node[last] = value;
    prune(ui.draft);
  }
  const fieldId = (path) => "f-" + path.replace(/[.[\]]+/g, "-").replace(/-$/, "");

  // -- history and the autosaved draft ----------------------------------------------------------
  function remember(path) {
    const now = Date.now();
    const coalesce = path && path === ui.lastEdit.path && now - ui.lastEdit.at < 1200;
    if (!coalesce) { ui.past.push(ui.snapshot); ui.future = []; }
    ui.lastEdit = { path, at: now };
  }
  // The draft is kept with its undo history (the last KEPT steps each way), so that
  // "Bring it back" after a reload can still undo what was done before it.
  const KEPT = 30;
  function store() {
    const kept = { draft: ui.draft, past: ui.past.slice(-KEPT), future: ui.future.slice(-KEPT), at: Date.now() };
    try { localStorage.setItem(STORE, JSON.stringify(kept)); } catch (e) {
      try { localStorage.setItem(STORE, JSON.stringify({ draft: ui.draft, at: kept.at })); } catch (e2) { /* private mode: no autosave */ }
    }
  }
  function changed(path, { structural = false } = {}) {
    remember(structural ? "" : path);
    ui.snapshot = JSON.stringify(ui.draft);
    store();
    if (structural) render();
    scheduleCheck();
    updateHistoryButtons();
  }
  function travel(from, to) {
    if (!from.length) return;
    to.push(ui.snapshot);
    ui.snapshot = from.pop();
    ui.draft = JSON.parse(ui.snapshot);
    ui.lastEdit = { path: "", at: 0 };
    store();
    render();
    scheduleCheck();
    updateHistoryButtons();
  }
  const undo = () => travel(ui.past, ui.future);
  const redo = () => travel(ui.future, ui.past);
  function updateHistoryButtons() {
    $("undo").disabled = !ui.past.length;
    $("redo").disabled = !ui.future.length;
  }
  function load(draft, { keepHistory = false, save = true, history = null } = {}) {
    if (keepHistory && ui.snapshot) ui.past.push(ui.snapshot);
    ui.draft = draft;
    ui.snapshot = JSON.stringify(draft);
    if (history) { ui.past = history.past; ui.future = history.future; } else if (!keepHistory) { ui.past = []; ui.future = []; }
    if (save) store();
    ui.story = null;
    $("story").hidden = true;
    render();
    scheduleCheck(0);
    updateHistoryButtons();
  }

  // -- talking to the engine ---------------------------------------------------------------------
  async function api(path, body) {
    const r = await fetch(path, body === undefined ? {} : {
      method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
    });
    let data = {};
    try { data = await r.json(); } catch (e) { data = { error: `the robot answered ${r.status}` }; }
    if (!r.ok) { const err = new Error(data.error || `error ${r.status}`); err.data = data; throw err; }
    return data;
  }
  let timer = null;
  function scheduleCheck(delay = 150) {
    ui.seq += 1;
    ui.checking = ui.seq;
    setVerdict();
    clearTimeout(timer);
    timer = setTimeout(check, delay);
  }
  async function check() {
    const seq = ui.seq;
    let report;
    try { report = await api("api/design/check", { draft: ui.draft }); } catch (e) {
      report = { valid: false, problems: [{ path: "", message: e.message }], warnings: [], board: null };
    }
    if (seq !== ui.seq) return;  // a newer edit is being checked
    ui.report = report;
    ui.checking = 0;
    ui.checkedSeq = seq;
    showReport();
  }
  function ready() { return ui.report && ui.report.valid && !ui.checking; }

  function setVerdict() {
    const v = $("verdict");
    const r = ui.report;
    if (ui.checking || !r) { v.textContent = "checking…"; v.dataset.state = "checking"; }
    else if (r.valid) {
      const w = r.warnings.length;
      v.textContent = `✓ Valid: ready to use and save${w ? ` (${w} warning${w > 1 ? "s" : ""} below)` : ""}.`;
      v.dataset.state = "valid";
    } else {
      const n = r.problems.length;
      v.textContent = `✗ ${n} problem${n > 1 ? "s" : ""} to fix before it can be saved (each is shown beside its field).`;
      v.dataset.state = "invalid";
    }
    const ok = ready();
    for (const id of ["use", "play-story", "save"]) $(id).disabled = !ok || (id === "save" && !ui.schemaInfo.folder);
    const dl = $("download");
    dl.setAttribute("aria-disabled", String(!ok));
    if (ok) {
      if (dl.dataset.url) URL.revokeObjectURL(dl.dataset.url);
      const url = URL.createObjectURL(new Blob([r.toml], { type: "application/toml" }));
      dl.href = url; dl.dataset.url = url; dl.download = r.file_name;
    } else dl.removeAttribute("href");
  }

  function showReport() {
    for (const el of document.querySelectorAll(".field-error")) { el.hidden = true; el.textContent = ""; }
    for (const el of document.querySelectorAll("[aria-invalid]")) el.removeAttribute("aria-invalid");
    for (const el of document.querySelectorAll(".part, .behaviour")) el.classList.remove("has-error");
    const r = ui.report;
    for (const p of r.problems) placeMessage(p, "✗ ");
    for (const n of r.notes || []) placeMessage(n, "ℹ ", "note");
    const list = $("warnings");
    list.textContent = "";
    const n = r.warnings.length;  // folded, so that the sticky bar stays one line high
    $("warnings-box").hidden = !n;
    $("warnings-count").textContent = `⚠ ${n} warning${n > 1 ? "s" : ""}: show`;
    for (const w of r.warnings) {
      const box = placeMessage(w, "⚠ ", "warning");
      const where = box.closest("fieldset.behaviour");
      const name = where ? where.querySelector("legend").textContent : w.path;
      const go = el("a", { href: `#${(where || box).id}`, title: w.path }, name);
      list.append(el("li", { dataset: { path: w.path } }, "⚠ ", go, `: ${w.message}`));
    }
    setVerdict();
    renderBoard();
  }
  // The message goes beside the field of its path, or the nearest enclosing part shown.
  function placeMessage(p, mark, kind = "problem") {
    const warning = kind !== "problem";
    let path = p.path;
    let box = null;
    while (path) {
      box = document.querySelector(`[data-error-for="${CSS.escape(path)}"]`);
      if (box) break;
      path = path.includes(".") || path.includes("[") ? path.replace(/(\.[^.[\]]+|\[\d+\])$/, "") : "";
    }
    box = box || $("err-root");
    box.hidden = false;
    const line = document.createElement("span");
    line.className = kind;
    line.textContent = mark + (path === p.path ? p.message : `${p.path.slice(path.length).replace(/^\./, "")}: ${p.message}`);
    box.append(line);
    const input = $(fieldId(path));
    if (input && !warning) input.setAttribute("aria-invalid", "true");
    const open = box.closest("details.response");
    if (open && kind !== "note") open.open = true;
    return box;
  }

  // -- the form, from the schema ------------------------------------------------------------------
  function el(tag, props = {}, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(props)) {
      if (k === "dataset") Object.assign(e.dataset, v);
      else if (k in e && k !== "list") e[k] = v;
      else e.setAttribute(k, v);
    }
    e.append(...children.filter((c) => c != null));
    return e;
  }
  function errorBox(path) {
    return el("p", { className: "field-error", id: "err-" + fieldId(path), hidden: true, dataset: { errorFor: path } });
  }
  function nodeAt(schemaPath) {  // the schema node of a slot path ("general.hello")
    let node = ui.schema;
    for (const k of schemaPath.split(".")) node = node && node.properties && node.properties[k];
    return node;
  }

  function valueInput(path, schema, label, { term = "", help = "" } = {}) {
    const id = fieldId(path);
    const value = getAt(path);
    const hint = [...new Set([help, schema["x-hint"] ?? schema.description])].filter(Boolean).join(" ");
    const hintId = id + "-hint";
    const describe = `${hint ? hintId + " " : ""}err-${id}`;
    let input;
    const commit = (v) => { setAt(path, v); changed(path); };
    if (schema.enum) {
      input = el("select", { id, "aria-describedby": describe });
      if (schema.default === undefined) input.append(el("option", { value: "" }, "— choose —"));
      const labels = schema["x-labels"] || {};
      for (const option of schema.enum) input.append(el("option", { value: option }, labels[option] || option));
      if (value !== undefined && !schema.enum.includes(value)) input.append(el("option", { value: String(value) }, String(value)));
      input.value = value === undefined ? (schema.default ?? "") : String(value);
      input.addEventListener("change", () => commit(input.value === "" ? undefined : input.value));
    } else if (schema.type === "number" || schema.type === "integer") {
      input = el("input", { id, type: "number", inputMode: "decimal", "aria-describedby": describe });
      if (schema.minimum !== undefined) input.min = schema.minimum;
      if (schema.maximum !== undefined) input.max = schema.maximum;
      input.step = schema.type === "integer" ? "1" : "any";
      input.placeholder = schema.default !== undefined ? String(schema.default) : "";
      input.value = value === undefined ? "" : String(value);
      input.addEventListener("input", () => {
        const raw = input.value.trim();
        // what was typed goes to the engine as it is: it says what is wrong with it
        commit(raw === "" ? (input.validity.badInput ? raw : undefined) : Number(raw));
      });
    } else if (schema.format === "color") return colourInput(path, schema, label, term, hint);
    else if (schema.anyOf && schema["x-levels"]) return brightnessInput(path, schema, label, term, hint);
    else {
      const long = (schema.maxLength || 0) > 1000;
      input = el(long ? "textarea" : "input", { id, "aria-describedby": describe });
      if (!long) input.type = "text";
      if (long) input.rows = 2;
      input.value = value === undefined ? "" : String(value);
      input.addEventListener("input", () => commit(input.value === "" && path !== "name" ? undefined : input.value));
    }
    return field(id, label, term, hint, input, path);
  }
  // The original software's name for a part, behind a "?" that a tap, a click or the
  // keyboard opens (a tooltip alone cannot be read on a touch screen).
  function termToggle(id, label, term) {
    if (!term) return [];
    const note = el("small", { className: "term-note", id: `${id}-term`, hidden: true }, `In the original software: ${term}`);
    const button = el("button", { type: "button", className: "term", "aria-expanded": "false", "aria-controls": note.id }, "?");
    button.setAttribute("aria-label", `original name of ${label}`);
    button.addEventListener("click", () => {
      note.hidden = !note.hidden;
      button.setAttribute("aria-expanded", String(!note.hidden));
    });
    return [button, note];
  }
  function field(id, label, term, hint, input, path) {
    const [button, note] = termToggle(id, label, term);
    const lab = el("label", { htmlFor: id }, label);
    return el("div", { className: "field" }, el("div", { className: "label-row" }, lab, button), note, input, errorBox(path),
      hint ? el("small", { id: id + "-hint", className: "hint" }, hint) : null);
  }
  function hexOf(value, named) {
    if (typeof value === "string") return named[value.trim().toLowerCase()] || (/^#[0-9a-f]{6}$/i.test(value) ? value.toLowerCase() : "#000000");
    if (Array.isArray(value) && value.length === 3) return "#" + value.map((c) => Math.round(Math.min(1, Math.max(0, Number(c) || 0)) * 255).toString(16).padStart(2, "0")).join("");
    return "#000000";
  }
  function colourInput(path, schema, label, term, hint) {
    const id = fieldId(path);
    const named = schema["x-named"] || {};
    const value = getAt(path);
    const shown = value === undefined ? (schema.default ?? "") : (Array.isArray(value) ? hexOf(value, named) : String(value));
    const text = el("input", { id, type: "text", value: shown, autocomplete: "off", spellcheck: false, "aria-describedby": `${id}-hint err-${id}`, placeholder: schema.default ?? "a name or #rrggbb" });
    const picker = el("input", { id: id + "-picker", type: "color", value: hexOf(shown, named), "aria-label": `${label}: colour picker`, title: "pick a colour" });
    text.addEventListener("input", () => {
      picker.value = hexOf(text.value, named);
      setAt(path, text.value === "" ? undefined : text.value);
      changed(path);
    });
    picker.addEventListener("input", () => {
      text.value = picker.value;
      setAt(path, picker.value);
      changed(path);
    });
    const box = el("span", { className: "colour" }, picker, text);
    return field(id, label, term, hint, box, path);
  }
  function brightnessInput(path, schema, label, term, hint) {
    const id = fieldId(path);
    const levels = schema["x-levels"];
    const value = getAt(path);
    const input = el("select", { id, "aria-describedby": `${id}-hint err-${id}` });
    for (const [name, level] of Object.entries(levels)) input.append(el("option", { value: name }, `${name} (${level} of 255)`));
    if (typeof value === "number") input.append(el("option", { value: String(value) }, `${value} of 255`));
    input.value = value === undefined ? (schema.default ?? "high") : String(value);
    input.addEventListener("change", () => {
      const v = input.value in levels ? input.value : Number(input.value);
      setAt(path, v);
      changed(path);
    });
    return field(id, label, term, hint, input, path);
  }

  const kindWords = (table) => ui.kinds[table].title;
  // shapes and colours in the words the server declares (vocab, color): no copy here
  const shapeName = (shape) => ui.words.shape[shape] || shape;
  const aShape = (shape) => ui.words.a_shape[shape] || shapeName(shape);
  const colourName = (hex) => ui.words.colour[hex] || hex;
  const phaseWords = (phase) => ui.schema["x-phases"][phase] || W.phaseWords(phase);
  function partsOf(path, table) {  // a behaviour's parts of one kind, each with its path
    const v = getAt(`${path}.${table}`);
    if (v === undefined) return [];
    return Array.isArray(v) ? v.map((_, i) => `${path}.${table}[${i}]`) : [`${path}.${table}`];
  }
  function defaultsOf(table) {
    const kind = ui.kinds[table];
    const out = {};
    for (const [name, p] of Object.entries(kind.properties)) {
      if (name === "name") continue;
      if (p.default !== undefined) out[name] = p.default;
      else if (p.enum) out[name] = p.enum[0];
      else if (p.format === "color") out[name] = "white";
    }
    return out;
  }
  function behaviourEditor(path, label, { term = "", help = "", removable = null } = {}) {
    const id = fieldId(path);
    const box = el("fieldset", { className: "behaviour", id });
    box.append(el("legend", {}, label), ...termToggle(id, label, term));
    if (help) box.append(el("small", { className: "hint" }, help));
    const bar = el("div", { className: "inline" });
    for (const table of ui.schema["x-kinds"]) {
      const words = kindWords(table);
      const has = partsOf(path, table).length > 0;
      const cb = el("input", { type: "checkbox", id: `${id}-has-${table}`, checked: has });
      cb.addEventListener("change", () => {
        setAt(`${path}.${table}`, cb.checked ? defaultsOf(table) : undefined);
        changed(path, { structural: true });
        const again = $(`${id}-has-${table}`);
        if (again) again.focus();
      });
      bar.append(el("label", { className: "check", htmlFor: cb.id }, cb, ` ${words}`));
    }
    const tryBtn = el("button", { type: "button", className: "try", id: `${id}-try` }, "▶ Try it");
    tryBtn.title = "Play exactly this behaviour on the robot now";
    tryBtn.addEventListener("click", () => tryIt(path, tryBtn));
    bar.append(tryBtn);
    if (removable) {
      const rm = el("button", { type: "button", className: "remove" }, "Remove");
      rm.setAttribute("aria-label", `remove ${label}`);
      rm.addEventListener("click", removable);
      bar.append(rm);
    }
    box.append(bar, el("p", { className: "try-result", role: "status", id: `${id}-try-result` }));
    box.append(errorBox(path));
    for (const table of ui.schema["x-kinds"]) {
      for (const partPath of partsOf(path, table)) box.append(partEditor(partPath, table));
    }
    return box;
  }
  function partEditor(path, table) {
    const kind = ui.kinds[table];
    const box = el("div", { className: "part", dataset: { kind: table } });
    box.append(el("h4", {}, `${kindWords(table)}${/\[\d+\]$/.test(path) ? " " + (Number(path.match(/\[(\d+)\]$/)[1]) + 1) : ""}`), errorBox(path));
    const grid = el("div", { className: "grid" });
    for (const [name, p] of Object.entries(kind.properties)) {
      if (name === "name") continue;
      grid.append(valueInput(`${path}.${name}`, p, p.title, { term: p["x-term"] }));
    }
    box.append(grid);
    return box;
  }
  function render() {
    const focused = document.activeElement && document.activeElement.id;
    const openDetails = new Set([...document.querySelectorAll("details[open]")].map((d) => d.id));
    const root = $("fields");
    root.textContent = "";
    root.append(el("p", { className: "field-error", id: "err-root", hidden: true, dataset: { errorFor: "" } }));
    const groups = {};  // the file's top level and each profile, as the engine groups them
    for (const g of ui.schema["x-groups"]) {
      groups[g.table] = el("fieldset", { className: "group", id: `g-${g.table || "about"}` },
        el("legend", g.term ? { title: g.term } : {}, g.label));
    }
    for (const slot of ui.schema["x-slots"]) {
      const top = slot.path.includes(".") ? slot.path.split(".")[0] : "";
      const box = groups[top];
      const node = nodeAt(slot.path);
      if (slot.kind === "value") box.append(valueInput(slot.path, node, slot.label, slot));
      else if (slot.kind === "behaviour") box.append(behaviourEditor(slot.path, slot.label, slot));
      else if (slot.kind === "behaviours") box.append(socialList(slot));
      else if (slot.kind === "responses") box.append(responsesEditor(slot, openDetails));
    }
    root.append(...Object.values(groups));
    if (focused && $(focused)) $(focused).focus();
    if (ui.report) showReport();
  }
  function socialList(slot) {
    const list = getAt(slot.path) || [];
    const box = el("div", { className: "social", id: fieldId(slot.path) },
      el("div", { className: "label-row" }, el("h3", {}, slot.label), ...termToggle(fieldId(slot.path), slot.label, slot.term)), el("small", { className: "hint" }, slot.help), errorBox(slot.path));
    list.forEach((_, i) => {
      box.append(behaviourEditor(`${slot.path}[${i}]`, `Friendly answer ${i + 1}`, {
        removable: () => { setAt(`${slot.path}[${i}]`, undefined); if (!(getAt(slot.path) || []).length) setAt(slot.path, undefined); changed(slot.path, { structural: true }); },
      }));
    });
    const add = el("button", { type: "button", id: fieldId(slot.path) + "-add" }, "+ Add a friendly answer");
    add.addEventListener("click", () => {
      const now = getAt(slot.path) || [];
      setAt(slot.path, [...now, { blink: defaultsOf("blink") }]);
      changed(slot.path, { structural: true });
    });
    box.append(add);
    return box;
  }
  function responsesEditor(slot, openDetails) {
    const phase = slot.path.split(".")[1];
    const box = el("div", { className: "responses", id: fieldId(slot.path) },
      el("div", { className: "label-row" }, el("h3", {}, slot.label), ...termToggle(fieldId(slot.path), slot.label, slot.term)), el("small", { className: "hint" }, slot.help), errorBox(slot.path));
    const everywhere = el("button", { type: "button", className: "everywhere", id: `${fieldId(slot.path)}-everywhere` },
      "Same answers in every part");
    everywhere.title = `Copy the ${phaseWords(phase)}'s answers to the other parts of the story (Undo takes it back)`;
    everywhere.addEventListener("click", () => sameEverywhere(phase, everywhere));
    box.append(everywhere);
    for (const shape of [...ui.schema["x-shapes"], "every"]) {
      const path = `${slot.path}.${shape}`;
      const words = shape === "every" ? "every other shape" : aShape(shape);
      const d = el("details", { id: `d-${fieldId(path)}`, className: "response" });
      const has = getAt(path) !== undefined;
      d.open = has || openDetails.has(d.id);
      d.append(el("summary", {}, `Answer to ${words}`, el("span", { className: "sum" }, has ? "" : " — nothing set")));
      d.append(behaviourEditor(path, `${phaseWords(phase)}: answer to ${words}`, { term: `${slot.term}[${shape}]` }));
      box.append(d);
    }
    return box;
  }

  // One answer for the whole story: a phase's answers copied to the other phases, one step
  // to undo. The parts' minutes and techniques stay theirs.
  function sameEverywhere(phase, button) {
    const answers = getAt(`creativity.${phase}.responses`);
    for (const other of Object.keys(ui.schema["x-phases"])) {
      if (other === phase) continue;
      setAt(`creativity.${other}.responses`, answers === undefined ? undefined : JSON.parse(JSON.stringify(answers)));
    }
    changed(`creativity.${phase}.responses`, { structural: true });
    say("everywhere", `Every part of the story now answers as the ${phaseWords(phase)} does (Undo takes it back).`, false);
    const again = $(button.id);
    if (again) again.focus();
  }

  // -- try it, use it, save it -----------------------------------------------------------------------
  async function tryIt(path, button) {
    const out = $(`${fieldId(path)}-try-result`);
    const behaviour = getAt(path);
    if (!behaviour) { out.textContent = "Nothing to play yet: tick Light or Move."; return; }
    out.textContent = "playing…";
    try {
      const r = await api("api/design/try", { path, behaviour });
      if (ui.said === "stop") say("", "", false);  // a new session runs: "Stopped" is no longer true
      out.textContent = r.seconds === null ? "Playing on the robot (until something else plays)." : `Playing on the robot for ${r.seconds} s.`;
    } catch (e) {
      out.textContent = "";
      if (e.data && e.data.problems) for (const p of e.data.problems) placeMessage(p, "✗ ");
      else out.textContent = e.message;
    }
    if (button) button.focus();
  }
  function say(id, text, isError) {
    ui.said = text ? id : "";
    $("tools-message").hidden = isError || !text;
    $("tools-error").hidden = !isError || !text;
    $(isError ? "tools-error" : "tools-message").textContent = text;
  }
  async function use({ open = false } = {}) {
    if (!ready()) return;
    try {
      const r = await api("api/design/use", { draft: ui.draft });
      say("use", `${r.using} is playing now: open the panel to play with it.`, false);
      $("tools-message").append(" ", el("a", { href: "./", id: "go-panel" }, "Open the panel"));
      if (open) location.href = "./";
    } catch (e) { say("use", e.message, true); }
  }
  async function save() {
    if (!ready()) return;
    try {
      const r = await api("api/design/save", { draft: ui.draft });
      say("save", `Saved on the robot as “${r.saved}”: it is in the panel's list, and 'yolo-robot run --character ${r.saved}' starts with it.`, false);
    } catch (e) { say("save", e.message, true); }
  }

  // -- the shape board -----------------------------------------------------------------------------
  function renderBoard() {
    const table = $("board");
    const board = ui.report && ui.report.board;
    table.textContent = "";
    if (!board) { table.append(el("caption", {}, "The board appears when the character has no problem left.")); return; }
    table.append(el("caption", { className: "sr-only" }, "What the robot answers to each shape in each part of the story"));
    const head = el("tr", {}, el("th", { scope: "col" }, "the child draws"));
    for (const col of board) head.append(el("th", { scope: "col" }, `${phaseWords(col.phase)}`, el("br"), el("small", {}, `${col.minutes} min · ${col.technique === "contrast" ? "contrast (surprise)" : "mirror (copy)"}`)));
    table.append(el("thead", {}, head));
    const body = el("tbody");
    ui.schema["x-shapes"].forEach((shape, row) => {
      const tr = el("tr", {}, el("th", { scope: "row" }, shapeName(shape)));
      for (const col of board) {
        const cell = col.cells[row];
        const td = el("td", { className: cell.empty ? "empty" : "", dataset: { phase: col.phase, shape } });
        if (cell.empty) td.append(el("span", { className: "flag" }, "⚠ no answer"), el("small", {}, cell.note));
        else {
          const first = cell.answers[0];
          const distinct = [...new Set(cell.answers.map((a) => a.summary))];
          const words = cell.technique === "mirror" ? first.summary
            : `a surprise: another shape's answer, ${distinct.length > 1 ? "one of " : ""}${distinct.join("; ")}`;
          td.append(el("span", {}, words));
          const play = el("button", { type: "button", className: "play" }, "▶");
          play.setAttribute("aria-label", `play the answer to ${aShape(shape)} in the ${phaseWords(col.phase)}`);
          play.addEventListener("click", () => tryIt(first.path, play));
          td.append(" ", play);
        }
        if (col.social_share) td.title = "About half the time, a friendly answer plays instead (the character has some).";
        tr.append(td);
      }
      body.append(tr);
    });
    table.append(body);
  }

  // -- the whole story -------------------------------------------------------------------------------
  async function preview() {
    $("story-error").hidden = true;
    if (!ready()) { $("story-error").hidden = false; $("story-error").textContent = "Fix the problems first: the preview plays a valid character."; return; }
    $("preview").disabled = true;
    $("preview").textContent = "Playing the story…";
    try {
      ui.story = await api("api/design/preview", { draft: ui.draft });
      const s = $("scrub");
      s.max = String(ui.story.seconds);
      s.value = "0";
      $("story").hidden = false;
      const list = $("story-events");
      list.textContent = "";
      for (const b of ui.story.behaviours) {
        const li = el("li", {}, el("button", { type: "button", className: "link" }, `${b.t.toFixed(1)} s`), ` ${b.words}`);
        li.querySelector("button").addEventListener("click", () => { s.value = String(b.t + 0.05); scrub(); s.focus(); });
        list.append(li);
      }
      scrub();
    } catch (e) {
      $("story-error").hidden = false;
      $("story-error").textContent = e.message;
    } finally {
      $("preview").disabled = false;
      $("preview").textContent = "Play the whole story (preview)";
    }
  }
  function lastBefore(list, t, key = (x) => x.t) {
    let lo = 0, hi = list.length - 1, found = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (key(list[mid]) <= t) { found = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return found < 0 ? null : list[found];
  }
  function scrub() {
    const st = ui.story;
    const t = Number($("scrub").value);
    $("scrub-time").textContent = `${t.toFixed(1)} s`;
    const light = lastBefore(st.lights, t, (x) => x[0]);
    const colour = light ? light[1] : "#000000";
    const sw = $("story-light");
    sw.style.background = colour;
    sw.dataset.light = colour;
    sw.setAttribute("aria-label", `light: ${colour === "#000000" ? "off" : colourName(colour)}`);
    const phase = lastBefore(st.phases, t);
    $("story-phase").textContent = phase ? phaseWords(phase.phase) : "before the story";
    const b = lastBefore(st.behaviours, t);
    const running = b && (b.end === null || b.end > t);
    $("story-doing").textContent = running ? b.words : "waiting";
  }

  // -- the robot's light, live ---------------------------------------------------------------------
  function connect() {
    const ws = new WebSocket(location.href.replace(/^http/, "ws").replace(/\/design.*$/, "/ws"));
    ws.onmessage = (m) => {
      const msg = JSON.parse(m.data);
      if (msg.type !== "state") return;
      const emitted = msg.light.emitted;
      document.documentElement.dataset.light = emitted;
      $("robot").style.background = emitted;
      const off = emitted === "#000000";
      $("robot").setAttribute("aria-label", `the robot's light: ${off ? "off" : colourName(emitted)}`);
      $("robot-words").textContent = msg.status === "running" ? `robot: ${off ? "light off" : "light " + colourName(emitted)}${msg.behavior ? " · " + W.doingWords(msg.behavior) : ""}` : "robot: no session (Try it starts one)";
    };
    ws.onclose = () => { $("robot-words").textContent = "robot: offline, reconnecting…"; setTimeout(connect, 1000); };
  }

  // -- starting ---------------------------------------------------------------------------------------
  async function startFrom(name) {
    try { load((await api(`api/design/start?name=${encodeURIComponent(name)}`)).draft, { keepHistory: true }); $("start-error").hidden = true; } catch (e) { $("start-error").hidden = false; $("start-error").textContent = e.message; }
  }
  async function init() {
    ui.schemaInfo = await api("api/design/schema");
    ui.schema = ui.schemaInfo.schema;
    ui.kinds = ui.schema.$defs;
    ui.words = ui.schema["x-words"];
    const sel = $("start-select");
    for (const name of ui.schemaInfo.characters) sel.append(el("option", { value: name }, name));
    if (!ui.schemaInfo.folder) {
      $("save").title = "This panel has no characters folder (YOLO_ROBOT_CHARACTERS_DIR): download the file instead";
      $("save-note").hidden = false;
    }
    $("start-load").addEventListener("click", () => startFrom(sel.value));
    $("start-blank").addEventListener("click", () => load({ name: "" }, { keepHistory: true }));
    $("open-file").addEventListener("change", async (ev) => {
      const file = ev.target.files[0];
      if (!file) return;
      try { load((await api("api/design/open", { text: await file.text() })).draft, { keepHistory: true }); $("start-error").hidden = true; } catch (e) { $("start-error").hidden = false; $("start-error").textContent = e.message; }
    });
    $("stop").addEventListener("click", async () => {
      try { await fetch("api/stop", { method: "POST" }); say("stop", "Stopped: the wheels are still and the session has ended.", false); } catch (e) { say("stop", `STOP could not reach the robot: ${e.message}`, true); }
    });
    $("undo").addEventListener("click", undo);
    $("redo").addEventListener("click", redo);
    $("use").addEventListener("click", () => use());
    $("play-story").addEventListener("click", () => use({ open: true }));
    $("save").addEventListener("click", save);
    $("preview").addEventListener("click", preview);
    $("scrub").addEventListener("input", scrub);
    $("download").addEventListener("click", (ev) => { if (!ready()) ev.preventDefault(); });
    document.addEventListener("keydown", (ev) => {
      const typing = ev.target.matches && ev.target.matches("input[type=text], input[type=number], textarea");
      if (!(ev.ctrlKey || ev.metaKey) || typing) return;
      if (ev.key === "z" && !ev.shiftKey) { ev.preventDefault(); undo(); } else if (ev.key === "y" || (ev.key === "Z" && ev.shiftKey)) { ev.preventDefault(); redo(); }
    });
    let kept = null;
    try { kept = JSON.parse(localStorage.getItem(STORE) || "null"); } catch (e) { kept = null; }
    load({ name: "" }, { save: false });  // the kept draft stays kept until the user chooses
    if (kept && kept.draft && JSON.stringify(kept.draft) !== JSON.stringify({ name: "" })) {
      $("restore").hidden = false;
      $("restore-name").textContent = kept.draft.name || "without a name";
      const strings = (list) => (Array.isArray(list) ? list.filter((x) => typeof x === "string") : []);
      $("restore-yes").addEventListener("click", () => {
        load(kept.draft, { history: { past: strings(kept.past), future: strings(kept.future) } });
        $("restore").hidden = true;
        const steps = ui.past.length;
        say("restore", steps ? `Brought back, with its last ${steps} step${steps > 1 ? "s" : ""} still undoable.` : "Brought back.", false);
      });
      $("restore-no").addEventListener("click", () => {
        $("restore").hidden = true;
        try { localStorage.removeItem(STORE); } catch (e) { /* ignore */ }
      });
    }
    connect();
    ui.started = true;
  }
  document.addEventListener("DOMContentLoaded", init);
})();

// Plain words for what the robot is doing, shared by the robot's panel (app.js) and the
// classroom page (hub.js). The log's own names stay in tooltips and the researcher view.
"use strict";

window.yoloWords = (() => {
  const SHAPE = {
    spikes: "zig-zag", curved: "wave", loops: "loops", straight: "straight line",
    rect: "rectangle", circle: "circle", forward_and_back: "forward-and-back", none: "no clear shape",
  };
  const A_SHAPE = {
    spikes: "a zig-zag", curved: "a wave", loops: "loops", straight: "a straight line",
    rect: "a rectangle", circle: "a circle", forward_and_back: "a forward-and-back",
  };
  const PHASE = {
    none: "not begun yet", rising_action: "beginning (rising action)",
    climax: "climax", falling_action: "ending (falling action)",
  };
  const ENDED = {
    panel_stop: "Stopped", hub_stop: "Stopped from the classroom panel", story_end: "Story finished", restart: "Restarted", shutdown: "Server stopped",
    time_limit: "Time limit reached", interrupted: "Stopped", sigint: "Stopped", sigterm: "Stopped",
    sighup: "Stopped (its terminal closed)", sigquit: "Stopped",
    replay_end: "Replay finished", replay_stopped: "Replay stopped",
  };
  const ROLE = {
    hello: "Saying hello: the story begins", goodbye: "Saying goodbye: the story is over",
    puppeteer: "Being held: it glows while you hold it", idle: "Waiting quietly",
    attention: "Calling for attention: nobody has touched it for a while",
    sync: "Flashing the video-sync pattern",
  };

  function shapeName(s) { return SHAPE[s] || String(s).replace(/_/g, " "); }
  function aShape(s) { return A_SHAPE[s] || shapeName(s); }

  function doingWords(b) {
    if (!b) return "Nothing";
    const i = b.info || {};
    if (b.role === "creativity") {
      const how = i.technique === "contrast" ? "contrast: a surprise" : i.technique || "";
      return `Answering your ${shapeName(i.shape)} with ${aShape(i.answered_with)}${how ? ` (${how})` : ""}`;
    }
    if (b.role === "social") return `Answering your touch (friendly move ${Number(i.index) + 1})`;
    if (b.role === "manual" || i.trigger === "manual") return "Playing the behaviour you chose (Wizard of Oz)";
    return ROLE[b.role] || b.role;
  }

  function technical(b) {
    if (!b) return "";
    const i = b.info || {};
    let why = b.role;
    if (b.role === "creativity") why = `creativity: ${i.technique} of ${i.shape} → ${i.answered_with}`;
    else if (b.role === "social") why = `social [${i.index}] (answer to a touch)`;
    else if (i.trigger === "manual") why = `${b.role} (Wizard of Oz)`;
    else if (i.trigger) why = `${b.role} (${i.trigger.replace(/_/g, " ")})`;
    return `${b.name} — ${why}`;
  }

  function statusWords(s) {
    if (s.status === "running") {
      if (s.paused) return "Paused";
      if (s.held) return "Held";
      if (s.phase === "none" && s.story_time === 0) return "Waiting for a touch";
      return "Playing";
    }
    if (s.status === "ended") {
      const r = s.end_reason || "";
      if (ENDED[r]) return ENDED[r];
      return r.startsWith("error") ? "Stopped by an error" : "Ended";
    }
    return "Not started";
  }

  function phaseWords(p) { return PHASE[p] || String(p ?? "").replace(/_/g, " "); }

  return { SHAPE, A_SHAPE, PHASE, ENDED, ROLE, shapeName, aShape, doingWords, technical,
    statusWords, phaseWords };
})();

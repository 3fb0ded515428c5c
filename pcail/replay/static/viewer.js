/*
 * PCAIL replay viewer: a thin control layer around viser's recorded-scene
 * client. The client (viser's own build, served beside this file) plays a
 * .viser recording in an iframe with ?playbackPath=; this layer keeps the
 * clock (play/pause, speed 0.25x-4x, loop), scrubs, follows the body or boat
 * with the camera and shows per-step values, and exposes that as a JS API so
 * that another view (a per-step chart) can stay in step with the 3D view.
 *
 *   const viewer = new PcailReplay.Viewer(element, {token});
 *   await viewer.load({replay: url, timeline: url});
 *   viewer.seek(t); viewer.play(); viewer.pause(); viewer.setSpeed(2);
 *   viewer.setLoop(false); viewer.setFollow(true);
 *   const off = viewer.onFrame(({frame, time, values}) => chart.cursor(frame));
 *
 * Frame t of a replay is shown from time t * dt to (t + 1) * dt. The viewer
 * drives the client only through its playback time field (typing a time
 * seeks and pauses the client), and reaches into the client's scene for the
 * follow camera only (if that fails, following is unavailable).
 * Plain ES2020, no dependencies, no network access besides the given URLs,
 * which must be of the page's own origin (the token is never sent elsewhere).
 */
(function () {
  "use strict";

  const SPEEDS = [0.25, 0.5, 1, 2, 4];
  const READY_TIMEOUT_MS = 30000;

  function el(tag, attrs, children) {
    const node = document.createElement(tag);
    Object.entries(attrs || {}).forEach(([k, v]) => {
      if (k === "text") node.textContent = v;
      else node.setAttribute(k, v);
    });
    (children || []).forEach((c) => node.appendChild(c));
    return node;
  }

  function format(value) {
    if (value === null || value === undefined) return "–";
    if (typeof value !== "number") return String(value);
    return Math.abs(value) >= 1000 ? value.toFixed(0) : value.toFixed(3);
  }

  /** Whether `url` (relative or absolute) is of this page's origin. */
  function sameOrigin(url) {
    try {
      return new URL(url, location.href).origin === location.origin;
    } catch (error) {
      return false;
    }
  }

  /**
   * Fetch with the API token; rejects on HTTP errors with the server's text,
   * and refuses a URL of another origin (the token stays with this service).
   */
  async function fetchAuthorized(url, token) {
    if (!sameOrigin(url)) {
      throw new Error(url + ": refused, another origin than " + location.origin);
    }
    const headers = token ? { Authorization: "Bearer " + token } : {};
    const response = await fetch(url, { headers });
    if (!response.ok) {
      const text = await response.text();
      const error = new Error(url + ": HTTP " + response.status + " " + text);
      error.status = response.status;
      throw error;
    }
    return response;
  }

  /** The viewer context of viser's client (scene nodes, camera controls). */
  function findViserContext(win) {
    const canvas = win.document.querySelector("canvas");
    if (!canvas) return null;
    const key = Object.keys(canvas).find((k) => k.startsWith("__reactFiber$"));
    for (let fiber = key ? canvas[key] : null; fiber; fiber = fiber.return) {
      const value = fiber.memoizedProps && fiber.memoizedProps.value;
      const mutable = value && value.mutable && value.mutable.current;
      if (mutable && "nodeRefFromName" in mutable && "cameraControl" in mutable) {
        return mutable;
      }
    }
    return null;
  }

  class Viewer {
    /**
     * @param {HTMLElement} root where the viewer draws itself.
     * @param {object} options `token` (API bearer token), `clientUrl` (viser's
     *   client, default `client/` beside this script's page), `autoplay`.
     */
    constructor(root, options) {
      const opts = options || {};
      this.root = root;
      this.token = opts.token || null;
      this.clientUrl = opts.clientUrl || new URL("client/", document.baseURI).href;
      this.autoplay = opts.autoplay !== false;
      this.controls = opts.controls !== false;
      this.timeline = null;
      this.frames = 0;
      this.dt = 0;
      this.frame = 0;
      this.time = 0;
      this.playing = false;
      this.speed = 1;
      this.loop = true;
      this.follow = false;
      this.loadMs = null;
      this._frameListeners = new Set();
      this._loadListeners = new Set();
      this._blobUrl = null;
      this._client = null;
      this._lastTick = null;
      this._shownFrame = -1;
      this._build();
      this._raf = requestAnimationFrame((now) => this._tick(now));
    }

    /** Frames changed listener: cb({frame, time, values}); returns an unsubscribe. */
    onFrame(cb) {
      this._frameListeners.add(cb);
      return () => this._frameListeners.delete(cb);
    }

    /** Loaded listener: cb(timeline); returns an unsubscribe. */
    onLoad(cb) {
      this._loadListeners.add(cb);
      return () => this._loadListeners.delete(cb);
    }

    /**
     * Load a replay: `replay` is the .viser URL, `timeline` its JSON URL (or the
     * timeline object itself). Resolves once the first frame is on screen.
     */
    async load(source) {
      const started = performance.now();
      this.pause();
      this._setState("loading");
      try {
        const [timeline, bytes] = await Promise.all([
          typeof source.timeline === "string"
            ? fetchAuthorized(source.timeline, this.token).then((r) => r.json())
            : Promise.resolve(source.timeline),
          fetchAuthorized(source.replay, this.token).then((r) => r.blob()),
        ]);
        if (this._blobUrl) URL.revokeObjectURL(this._blobUrl);
        this._blobUrl = URL.createObjectURL(bytes);
        this._client = null;
        this.timeline = timeline;
        this.frames = timeline.frames;
        this.dt = timeline.dt;
        this._shownFrame = -1;
        await this._openClient(this._blobUrl);
        this._layoutTimeline();
        this.seek(0);
        await this._sceneBuilt();
        this.loadMs = performance.now() - started;
        this._setState("ready");
        this._loadListeners.forEach((cb) => cb(timeline));
        if (this.autoplay) this.play();
      } catch (error) {
        this._setState("error", String(error.message || error));
        throw error;
      }
    }

    play() {
      if (!this.frames) return;
      if (this.frame >= this.frames - 1 && !this.loop) this.seek(0);
      this.playing = true;
      this._lastTick = null;
      this._syncControls();
    }

    pause() {
      this.playing = false;
      this._syncControls();
    }

    toggle() {
      if (this.playing) this.pause();
      else this.play();
    }

    /** Show frame t (clamped to the replay); playback goes on from there. */
    seek(t) {
      const frame = Math.max(0, Math.min(this.frames - 1, Math.round(t)));
      this.time = frame * this.dt;
      this._setFrame(frame);
    }

    setSpeed(speed) {
      this.speed = Math.max(0.25, Math.min(4, Number(speed)));
      this._syncControls();
    }

    setLoop(loop) {
      this.loop = Boolean(loop);
      this._syncControls();
    }

    /** Keep the focus node (body or boat) at the camera's target. */
    setFollow(follow) {
      this.follow = Boolean(follow) && this._canFollow();
      const spec = this.timeline && this.timeline.follow;
      if (this.follow && spec && spec.distance) {
        this._client.cameraControl.dollyTo(spec.distance, false);
      }
      this._syncControls();
    }

    /** Values of every series at a frame, by series key. */
    valuesAt(frame) {
      const out = {};
      ((this.timeline && this.timeline.series) || []).forEach((s) => {
        out[s.key] = s.values[frame];
      });
      return out;
    }

    destroy() {
      cancelAnimationFrame(this._raf);
      if (this._blobUrl) URL.revokeObjectURL(this._blobUrl);
      this.root.replaceChildren();
    }

    // -- internals ----------------------------------------------------------
    _build() {
      this.root.classList.add("pcail-replay");
      this.iframe = el("iframe", { class: "pcail-replay-scene", title: "3D replay" });
      this.status = el("div", { class: "pcail-replay-status" });
      this.values = el("table", { class: "pcail-replay-values" });
      this.playButton = el("button", { class: "pcail-replay-play", type: "button" });
      this.scrubber = el("input", {
        class: "pcail-replay-scrub", type: "range", min: "0", max: "0", step: "1",
        value: "0", "aria-label": "frame",
      });
      this.clock = el("span", { class: "pcail-replay-clock" });
      this.speedSelect = el("select", { class: "pcail-replay-speed", "aria-label": "speed" });
      SPEEDS.forEach((s) => {
        this.speedSelect.appendChild(el("option", { value: String(s), text: s + "x" }));
      });
      this.loopBox = el("input", { type: "checkbox", class: "pcail-replay-loop" });
      this.followBox = el("input", { type: "checkbox", class: "pcail-replay-follow" });
      const bar = el("div", { class: "pcail-replay-bar" }, [
        this.playButton, this.scrubber, this.clock, this.speedSelect,
        el("label", {}, [this.loopBox, document.createTextNode(" loop")]),
        el("label", {}, [this.followBox, document.createTextNode(" follow")]),
      ]);
      // A page with its own play control and slider (Labeling) hides this bar.
      if (!this.controls) bar.style.display = "none";
      const main = el("div", { class: "pcail-replay-main" }, [
        el("div", { class: "pcail-replay-stage" }, [this.iframe, this.status]),
        el("aside", { class: "pcail-replay-side" }, [this.values]),
      ]);
      this.root.replaceChildren(main, bar);
      this.playButton.addEventListener("click", () => this.toggle());
      this.scrubber.addEventListener("input", () => this.seek(Number(this.scrubber.value)));
      this.speedSelect.addEventListener("change", () => this.setSpeed(this.speedSelect.value));
      this.loopBox.addEventListener("change", () => this.setLoop(this.loopBox.checked));
      this.followBox.addEventListener("change", () => this.setFollow(this.followBox.checked));
      this.root.addEventListener("keydown", (e) => this._key(e));
      this._setState("empty");
      this._syncControls();
    }

    _key(event) {
      if (event.target instanceof HTMLInputElement && event.target.type !== "range") return;
      if (event.code === "Space") this.toggle();
      else if (event.code === "ArrowRight") this.seek(this.frame + 1);
      else if (event.code === "ArrowLeft") this.seek(this.frame - 1);
      else return;
      event.preventDefault();
      event.stopImmediatePropagation();
    }

    _setState(state, message) {
      this.root.dataset.state = state;
      this.status.textContent =
        state === "loading" ? "loading…" : state === "error" ? message : "";
      this.status.hidden = !this.status.textContent;
    }

    async _openClient(blobUrl) {
      const url = new URL(this.clientUrl);
      url.searchParams.set("playbackPath", blobUrl);
      // The client's panels follow the page's dark theme (viser's ?darkMode).
      if (window.matchMedia && matchMedia("(prefers-color-scheme: dark)").matches) {
        url.searchParams.set("darkMode", "1");
      }
      const loaded = new Promise((resolve) => {
        this.iframe.addEventListener("load", resolve, { once: true });
      });
      this.iframe.src = url.href;
      await loaded;
      const win = this.iframe.contentWindow;
      const deadline = performance.now() + READY_TIMEOUT_MS;
      let input = null;
      while (!(input = win.document.querySelector("input.mantine-NumberInput-input"))) {
        if (performance.now() > deadline) throw new Error("the 3D client did not start");
        await new Promise((r) => setTimeout(r, 25));
      }
      // The client's own playback bar is replaced by this viewer's controls.
      const bar = input.closest(".mantine-Paper-root");
      if (bar) bar.style.display = "none";
      const style = win.document.createElement("style");
      style.textContent = ".mantine-Notifications-root{display:none!important}";
      win.document.head.appendChild(style);
      win.addEventListener("keydown", (e) => this._key(e), true);
      this._timeInput = input;
      this._valueSetter = Object.getOwnPropertyDescriptor(
        win.HTMLInputElement.prototype, "value").set;
      this._client = findViserContext(win);
    }

    /** Resolves once the client has made the posed nodes (when it can be asked). */
    async _sceneBuilt() {
      const deadline = performance.now() + READY_TIMEOUT_MS;
      const made = () => (this.timeline.nodes || []).every(
        (name) => this._client.nodeRefFromName[name]);
      while (this._client && !made()) {
        if (performance.now() > deadline) throw new Error("the 3D scene did not build");
        await new Promise((r) => setTimeout(r, 25));
      }
    }

    _canFollow() {
      const spec = this.timeline && this.timeline.follow;
      return Boolean(spec && this._client && this._client.cameraControl);
    }

    _layoutTimeline() {
      this.scrubber.max = String(Math.max(0, this.frames - 1));
      this.values.replaceChildren();
      this._cells = {};
      (this.timeline.series || []).forEach((s) => {
        const cell = el("td", { class: "value", "data-key": s.key });
        this._cells[s.key] = cell;
        this.values.appendChild(el("tr", {}, [el("th", { text: s.label }), cell]));
      });
      if (!this._canFollow()) this.follow = false;
      this._syncControls();
    }

    _tick(now) {
      this._raf = requestAnimationFrame((t) => this._tick(t));
      if (this.playing && this.frames) {
        if (this._lastTick !== null) {
          this.time += ((now - this._lastTick) / 1000) * this.speed;
        }
        this._lastTick = now;
        const duration = this.frames * this.dt;
        if (this.time >= duration) {
          if (this.loop) this.time %= duration;
          else {
            this.time = (this.frames - 1) * this.dt;
            this.pause();
          }
        }
        this._setFrame(Math.min(this.frames - 1, Math.floor(this.time / this.dt)));
      }
      if (this.follow) this._followFocus();
    }

    _setFrame(frame) {
      this.frame = frame;
      if (frame === this._shownFrame) return;
      this._shownFrame = frame;
      if (this._timeInput) {
        // Midway through the frame's interval: clear of float rounding at its ends.
        this._valueSetter.call(this._timeInput, ((frame + 0.5) * this.dt).toFixed(6));
        this._timeInput.dispatchEvent(
          new this.iframe.contentWindow.Event("input", { bubbles: true }));
      }
      const values = this.valuesAt(frame);
      Object.entries(this._cells || {}).forEach(([key, cell]) => {
        cell.textContent = format(values[key]);
      });
      this._syncControls();
      const event = { frame, time: frame * this.dt, values };
      this._frameListeners.forEach((cb) => cb(event));
    }

    _followFocus() {
      const node = this._client.nodeRefFromName[this.timeline.follow.node];
      if (!node) return;
      const target = node.position.clone();
      node.getWorldPosition(target);
      this._client.cameraControl.moveTo(target.x, target.y, target.z, false);
    }

    _syncControls() {
      this.playButton.textContent = this.playing ? "❚❚" : "▶";
      this.playButton.setAttribute("aria-label", this.playing ? "pause" : "play");
      this.scrubber.value = String(this.frame);
      const total = Math.max(0, this.frames - 1);
      this.clock.textContent =
        "step " + this.frame + " / " + total + " · " + (this.frame * this.dt).toFixed(2) + " s";
      this.speedSelect.value = String(this.speed);
      this.loopBox.checked = this.loop;
      this.followBox.checked = this.follow;
      this.followBox.disabled = !this._canFollow();
    }
  }

  /**
   * Follow a training run: poll its newest evaluation episode and load each new
   * one into the viewer. `latest` is the URL of the newest rollout (JSON with
   * `id`), `urls(id)` gives {replay, timeline} for a rollout id.
   */
  class LiveFollower {
    constructor(viewer, options) {
      this.viewer = viewer;
      this.latest = options.latest;
      this.urls = options.urls;
      this.intervalMs = options.intervalMs || 2000;
      this.rolloutId = null;
      this.rollout = null;
      this._listeners = new Set();
      this._timer = null;
    }

    /** New rollout listener: cb(rollout); returns an unsubscribe. */
    onRollout(cb) {
      this._listeners.add(cb);
      return () => this._listeners.delete(cb);
    }

    start() {
      const poll = async () => {
        try {
          await this.check();
        } catch (error) {
          if (error.status !== 404) console.warn("live replay:", error);
        }
        this._timer = setTimeout(poll, this.intervalMs);
      };
      poll();
    }

    stop() {
      clearTimeout(this._timer);
    }

    async check() {
      const response = await fetchAuthorized(this.latest, this.viewer.token);
      const rollout = await response.json();
      if (rollout.id === this.rolloutId) return;
      await this.viewer.load(this.urls(rollout.id));
      this.rolloutId = rollout.id;
      this.rollout = rollout;
      this._listeners.forEach((cb) => cb(rollout));
    }
  }

  window.PcailReplay = { Viewer, LiveFollower, fetchAuthorized, sameOrigin };
})();

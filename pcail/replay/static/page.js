/*
 * The standalone replay page (viewer.html). Query parameters:
 *   run=<id>&rollout=<id>          one evaluation episode of a run
 *   run=<id>&live=1                follow the run's newest evaluation episode
 *   dataset=<id>&trajectory=<k>    one demonstration trajectory
 *   ghost_dataset=<id>&ghost_trajectory=<k>   overlay a demonstration (runs)
 *   replay=<url>&timeline=<url>    any replay file and its timeline
 *   api=<url>                      the API root (default: the page's parent)
 *   controls=0                     no play bar (the embedding page has its own)
 * The API token comes from the URL fragment (#token=...), then this tab's
 * sessionStorage or localStorage key "pcail.token". Every URL must be of this
 * page's own origin: another one is refused, so the token never leaves it.
 */
(function () {
  "use strict";
  const params = new URLSearchParams(location.search);
  const note = document.getElementById("note");
  const foreign = ["api", "replay", "timeline"].filter(
    (name) => params.get(name) && !PcailReplay.sameOrigin(params.get(name)));
  if (foreign.length) {
    note.textContent = "refused: " + foreign.join(", ") +
      " names another origin; the viewer talks only to " + location.origin;
    return;
  }
  const api = new URL(params.get("api") || "../", location.href).href;
  const fragment = new URLSearchParams(location.hash.slice(1));
  if (fragment.get("token")) {
    sessionStorage.setItem("pcail.token", fragment.get("token"));
    history.replaceState(null, "", location.pathname + location.search);
  }
  const token =
    sessionStorage.getItem("pcail.token") || localStorage.getItem("pcail.token");
  const viewer = new PcailReplay.Viewer(document.getElementById("viewer"), {
    token,
    clientUrl: new URL("client/", location.href).href,
    controls: params.get("controls") !== "0",
  });
  window.viewer = viewer;
  const title = document.getElementById("title");

  const ghost = new URLSearchParams();
  if (params.get("ghost_dataset")) {
    ghost.set("ghost_dataset", params.get("ghost_dataset"));
    ghost.set("ghost_trajectory", params.get("ghost_trajectory") || "0");
  }
  const suffix = ghost.toString() ? "?" + ghost : "";
  const run = params.get("run");
  const rolloutUrls = (id) => {
    const base = api + "runs/" + run + "/rollouts/" + id;
    return { replay: base + "/replay" + suffix, timeline: base + "/timeline" + suffix };
  };

  viewer.onLoad((timeline) => {
    const info = timeline.info || {};
    const parts = [timeline.env_id];
    if (info.iteration !== undefined) parts.push("iteration " + info.iteration);
    if (info.trajectory !== undefined) parts.push("trajectory " + info.trajectory);
    if (info.return !== undefined) parts.push("return " + Number(info.return).toFixed(1));
    title.textContent = parts.join(" · ");
  });

  const show = (error) => { note.textContent = String(error.message || error); };
  if (params.get("replay")) {
    viewer.load({
      replay: new URL(params.get("replay"), location.href).href,
      timeline: new URL(params.get("timeline"), location.href).href,
    }).catch(show);
  } else if (run && params.get("live")) {
    note.textContent = "live: waiting for the first evaluation episode…";
    const live = new PcailReplay.LiveFollower(viewer, {
      latest: api + "runs/" + run + "/rollouts/latest",
      urls: rolloutUrls,
    });
    live.onRollout((r) => { note.textContent = "live: rollout " + r.id + ", step " + r.step; });
    window.live = live;
    live.start();
  } else if (run && params.get("rollout")) {
    viewer.load(rolloutUrls(params.get("rollout"))).catch(show);
  } else if (params.get("dataset")) {
    const base = api + "datasets/" + params.get("dataset") + "/trajectories/" +
      (params.get("trajectory") || "0");
    viewer.load({ replay: base + "/replay", timeline: base + "/timeline" }).catch(show);
  } else {
    note.textContent = "nothing to show: see the query parameters in page.js";
  }
  document.getElementById("viewer").focus();
})();

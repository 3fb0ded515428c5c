/**
 * One drive session's websocket: episodes, the boat's states, the inputs sent.
 *
 * Per-step states go into a mutable `track` that the frame loop reads (no
 * re-render per frame); the HUD gets the latest state as React state.
 * Every input gets a `seq`; the frame loop reports, through the User Timing
 * API, the time from the input's event to the first frame drawn from a step
 * that applied it (`drive-input-to-frame`) and from a step's server stamp to
 * the frame that drew it (`drive-step-to-frame`).
 */
import { useCallback, useEffect, useRef, useState } from "react";
import type { DriveInput } from "./input";
import type { DriveState, EpisodeEnd, EpisodeStart, ServerMessage } from "./protocol";

export type Track = {
  /** The state before `latest` (interpolated from), and the latest. */
  prev: DriveState | null;
  latest: DriveState | null;
  /** `performance.now()` when `latest` arrived. */
  arrivedAt: number;
  /** Wall-clock ms between steps. */
  periodMs: number;
  /** Boat positions so far in this episode. */
  trail: [number, number][];
  /** Inputs sent and not yet seen applied: seq -> event time. */
  pending: Map<number, number>;
  /** The newest state already drawn (its step), for once-per-step timing. */
  drawnStep: number;
};

export type SocketStatus = "idle" | "connecting" | "open" | "closed";

function emptyTrack(): Track {
  return {
    prev: null,
    latest: null,
    arrivedAt: 0,
    periodMs: 500,
    trail: [],
    pending: new Map(),
    drawnStep: -1,
  };
}

export function useDriveSocket() {
  const socket = useRef<WebSocket | null>(null);
  const track = useRef<Track>(emptyTrack());
  const seq = useRef(0);
  const [status, setStatus] = useState<SocketStatus>("idle");
  const [episode, setEpisode] = useState<EpisodeStart | null>(null);
  const [state, setState] = useState<DriveState | null>(null);
  const [end, setEnd] = useState<EpisodeEnd | null>(null);
  const [running, setRunning] = useState(false);
  const [error, setError] = useState<string | null>(null);

  const onMessage = useCallback((message: ServerMessage) => {
    const t = track.current;
    if (message.type === "episode") {
      Object.assign(t, emptyTrack(), {
        latest: message.state,
        arrivedAt: performance.now(),
        periodMs: (1000 * message.control_period) / message.time_scale,
        trail: [[message.state.pose[0], message.state.pose[1]]],
        pending: t.pending,
      });
      setEpisode(message);
      setState(message.state);
      setEnd(null);
      setRunning(true);
    } else if (message.type === "state") {
      t.prev = t.latest;
      t.latest = message;
      t.arrivedAt = performance.now();
      t.trail.push([message.pose[0], message.pose[1]]);
      setState(message);
    } else if (message.type === "end") {
      setEnd(message);
      setRunning(false);
    } else {
      setError(message.detail);
      if (message.field === "episode") setRunning(false);
    }
  }, []);

  const connect = useCallback(
    (url: string) => {
      socket.current?.close();
      setStatus("connecting");
      setError(null);
      setEpisode(null);
      setState(null);
      setEnd(null);
      const ws = new WebSocket(url);
      socket.current = ws;
      ws.onopen = () => setStatus("open");
      ws.onclose = () => {
        if (socket.current === ws) setStatus("closed");
        setRunning(false);
      };
      ws.onerror = () => setError("the drive connection failed");
      ws.onmessage = (event) => onMessage(JSON.parse(String(event.data)) as ServerMessage);
    },
    [onMessage],
  );

  const send = useCallback((message: object) => {
    const ws = socket.current;
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(message));
  }, []);

  const start = useCallback(() => send({ type: "start" }), [send]);
  const stop = useCallback(() => send({ type: "stop" }), [send]);

  /** Send the operator's input; `eventTime` is its event's `performance.now()`. */
  const sendInput = useCallback(
    (input: DriveInput, device: "keyboard" | "gamepad", eventTime: number) => {
      seq.current += 1;
      track.current.pending.set(seq.current, eventTime);
      send({ type: "input", ...input, seq: seq.current, device });
    },
    [send],
  );

  const disconnect = useCallback(() => {
    socket.current?.close();
    socket.current = null;
    setStatus("idle");
  }, []);

  useEffect(() => () => socket.current?.close(), []);

  return {
    status,
    episode,
    state,
    end,
    error,
    running,
    track,
    connect,
    start,
    stop,
    sendInput,
    disconnect,
  };
}

/**
 * After a frame drew `drawn` (the latest state): time the inputs it applied
 * for the first time and the step's way from the server to the screen.
 */
export function markFrame(t: Track, now: number): void {
  const drawn = t.latest;
  if (!drawn || drawn.step === t.drawnStep) return;
  t.drawnStep = drawn.step;
  const wallNow = performance.timeOrigin + now;
  performance.measure("drive-step-to-frame", {
    start: drawn.stamp - performance.timeOrigin,
    end: now,
    detail: { step: drawn.step, ms: wallNow - drawn.stamp },
  });
  for (const [seq, at] of t.pending) {
    if (seq > drawn.input_seq) continue;
    t.pending.delete(seq);
    if (seq === drawn.input_seq && drawn.step > 0) {
      performance.measure("drive-input-to-frame", { start: at, end: now, detail: { seq } });
    }
  }
}

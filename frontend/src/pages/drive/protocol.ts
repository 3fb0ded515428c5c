/**
 * The drive websocket's messages (pcail_service/drive/connection.py is the other side)
 * and the socket's URL.
 */

export type Layout = {
  obstacles: [number, number, number][];
  start: [number, number, number];
  target: [number, number];
  current: [number, number];
  half_size: number;
};

/** The boat after a step: metres, m/s, degrees (bearing clockwise from the bow). */
export type DriveState = {
  step: number;
  pose: [number, number, number];
  speed: number;
  distance: number;
  bearing: number;
  clearance: number;
  thrusters: [number, number];
  outcome: Outcome | null;
  input_seq: number;
  /** Server wall clock (ms since the epoch) when the state was sent. */
  stamp: number;
};

export type Outcome = "success" | "collision" | "timeout" | "truncated";

export type EpisodeStart = {
  type: "episode";
  episode: number;
  layout: Layout;
  bounds: { half_size: number };
  success_radius: number;
  hull_radius: number;
  control_period: number;
  max_steps: number;
  time_scale: number;
  state: DriveState;
};

export type EpisodeEnd = {
  type: "end";
  episode: number;
  outcome: Outcome;
  end_reason: string;
  metrics: {
    success: boolean;
    collision: boolean;
    path_length: number;
    straight_line_distance: number;
    path_efficiency: number | null;
    min_clearance: number;
    return: number;
    steps: number;
  };
  trajectory: number | null;
};

export type ServerMessage =
  | EpisodeStart
  | ({ type: "state" } & DriveState)
  | EpisodeEnd
  | { type: "error"; status: number; field: string; detail: string };

export type ClientMessage =
  | { type: "start" }
  | { type: "stop" }
  | {
      type: "input";
      throttle: number;
      steering: number;
      seq: number;
      device: "keyboard" | "gamepad";
    };

/** `ws(s)://<this host><path>` for a session's socket path (the cookie signs it). */
export function socketUrl(path: string, location: Location): string {
  const scheme = location.protocol === "https:" ? "wss:" : "ws:";
  return `${scheme}//${location.host}${path}`;
}

export const OUTCOME_TEXT: Record<Outcome, string> = {
  success: "Target reached",
  collision: "Collision",
  timeout: "Out of time",
  truncated: "Episode stopped",
};

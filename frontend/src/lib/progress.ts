/**
 * A run's progress as a researcher reads it: timesteps done of the total,
 * steps per second, elapsed time and the time left (ETA).
 *
 * `done` is the larger of the run's stored progress and the newest
 * `time/timesteps` point of its metrics (the charts never run ahead of the
 * progress bar); steps/s is the newest `perf/steps_per_s` when the metrics are
 * at hand, else the average since the start.
 */
import { formatDuration, runSeconds } from "./format";

export type RunLike = {
  status: string;
  progress_done: number;
  progress_total: number;
  started_at?: string | null;
  finished_at?: string | null;
};

export type Progress = {
  done: number;
  total: number;
  /** In [0, 1]; 0 when the total is unknown. */
  fraction: number;
  stepsPerS: number | null;
  elapsedS: number | null;
  /** Seconds left at the current speed; null when finished or unknown. */
  etaS: number | null;
};

const ACTIVE = new Set(["pending", "running"]);

export function runProgress(
  run: RunLike,
  latest: { timesteps?: number | null; stepsPerS?: number | null } = {},
  now: number = Date.now(),
): Progress {
  const total = Math.max(0, run.progress_total || 0);
  let done = Math.max(run.progress_done || 0, latest.timesteps ?? 0);
  if (total) done = Math.min(done, total);
  const elapsedS = runSeconds(run, now);
  let stepsPerS = latest.stepsPerS ?? null;
  if ((stepsPerS === null || !Number.isFinite(stepsPerS) || stepsPerS <= 0) && elapsedS && done > 0) {
    stepsPerS = done / elapsedS;
  }
  if (stepsPerS !== null && (!Number.isFinite(stepsPerS) || stepsPerS <= 0)) stepsPerS = null;
  const running = run.status === "running";
  const etaS = running && total && stepsPerS ? (total - done) / stepsPerS : null;
  return { done, total, fraction: total ? done / total : 0, stepsPerS, elapsedS, etaS };
}

export function formatCount(n: number): string {
  return Math.round(n).toLocaleString("en-US");
}

/** `5,120 / 1,000,448 timesteps (1 %)`. */
export function progressText(p: Progress): string {
  if (!p.total) return p.done ? `${formatCount(p.done)} timesteps` : "not started";
  return `${formatCount(p.done)} / ${formatCount(p.total)} timesteps (${Math.floor(100 * p.fraction)} %)`;
}

/** `1,850 steps/s · 25s elapsed · 8m 58s left`, the parts that are known. */
export function speedText(p: Progress, status: string): string {
  const parts: string[] = [];
  if (p.stepsPerS) parts.push(`${formatCount(p.stepsPerS)} steps/s`);
  if (p.elapsedS !== null) parts.push(`${formatDuration(p.elapsedS)} elapsed`);
  if (p.etaS !== null) parts.push(`about ${formatDuration(p.etaS)} left`);
  else if (ACTIVE.has(status) && status === "pending") parts.push("waiting for a worker");
  return parts.join(" · ");
}

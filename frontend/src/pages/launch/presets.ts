/**
 * Launch presets (`GET /presets`): budgets with their expected time, and
 * whether a run is long enough for PCAIL's phase-aware schedule to act.
 */
import { formatDuration } from "../../lib/format";
import { formatCount } from "../../lib/progress";
import type { Values } from "./form";

export type Preset = {
  name: string;
  label: string;
  total_timesteps: number;
  eval_every: number;
  iterations: number;
  expected_s: number;
  explanation: string;
};
export type TaskPresets = {
  env_id: string;
  steps_per_s: number;
  speed_source: string;
  steps_per_iteration: number;
  schedule_window: number;
  presets: Preset[];
};

const num = (v: string | undefined, fallback: number) => {
  const n = Number(v);
  return v !== undefined && v !== "" && Number.isFinite(n) && n > 0 ? n : fallback;
};

/** Iterations the form's values give (PPO collects n_envs x n_steps per iteration). */
export function iterationsOf(values: Values, task: TaskPresets | undefined): number {
  const perIter = num(values["ppo.n_envs"], 1) * num(values["ppo.n_steps"], task ? task.steps_per_iteration : 2048);
  return Math.max(1, Math.ceil(num(values.total_timesteps, 1) / perIter));
}

/** `about 3m 03s at 808 steps/s (measured 2026-12-16)`. */
export function expectedText(values: Values, task: TaskPresets | undefined): string {
  if (!task) return "";
  const seconds = num(values.total_timesteps, 0) / task.steps_per_s;
  return `about ${formatDuration(seconds)} of training at ${formatCount(task.steps_per_s)} steps/s (${task.speed_source})`;
}

/** Why PCAIL's schedule will stay flat, or null when the run is long enough. */
export function scheduleWarning(algo: string, values: Values, task: TaskPresets | undefined): string | null {
  if (!algo.startsWith("pcail")) return null;
  const window = num(values["params.window"], task?.schedule_window ?? 100);
  const iterations = iterationsOf(values, task);
  if (iterations > window) return null;
  return (
    `This run has ${iterations} iteration${iterations === 1 ? "" : "s"}; PCAIL's schedule measures progress ` +
    `over a window of ${window} iterations, so alpha stays at alpha0 for the whole run. ` +
    `Choose the Standard preset, or lower params.window, to see the schedule act.`
  );
}

/** The values a preset sets. */
export function presetValues(p: Preset): Values {
  return { total_timesteps: String(p.total_timesteps), eval_every: String(p.eval_every) };
}

/** The default dataset of a task: a bundled one if there is, else the newest. */
export function defaultDataset<D extends { id: number; env_id: string; source: string }>(datasets: D[], env: string): D | undefined {
  const own = datasets.filter((d) => d.env_id === env);
  return own.find((d) => d.source === "bundled") ?? own[0];
}

/**
 * Per-step series of a trajectory (`GET /datasets/{id}/trajectories/{k}`) for a
 * chart: the reward, each action dimension and each observation dimension,
 * picked by key (`rews`, `acts.0`, `obs.3`).
 */
import type { Schemas } from "../api/client";
import type { ChartSeries } from "./StepChart";

export type TrajectoryArrays = Schemas["TrajectoryArrays"];
export type SeriesOption = { key: string; label: string };

/** Every series the arrays hold, reward first. */
export function seriesOptions(arrays: TrajectoryArrays): SeriesOption[] {
  const options: SeriesOption[] = [];
  if (arrays.rews) options.push({ key: "rews", label: "reward" });
  (arrays.acts[0] ?? []).forEach((_, i) => options.push({ key: `acts.${i}`, label: `action ${i}` }));
  (arrays.obs[0] ?? []).forEach((_, i) =>
    options.push({ key: `obs.${i}`, label: `observation ${i}` }),
  );
  return options;
}

/** What a chart shows first: the reward if there is one, else the first action. */
export function defaultSeries(arrays: TrajectoryArrays): string[] {
  return arrays.rews ? ["rews"] : arrays.acts[0]?.length ? ["acts.0"] : [];
}

/** The picked series, in the order of {@link seriesOptions}; unknown keys are skipped. */
export function pickSeries(arrays: TrajectoryArrays, keys: readonly string[]): ChartSeries[] {
  const wanted = new Set(keys);
  return seriesOptions(arrays)
    .filter((o) => wanted.has(o.key))
    .map((o) => {
      if (o.key === "rews") return { label: o.label, values: arrays.rews ?? [] };
      const [field, dim] = o.key.split(".");
      const rows = field === "acts" ? arrays.acts : arrays.obs;
      return { label: o.label, values: rows.map((row) => row[Number(dim)] ?? null) };
    });
}

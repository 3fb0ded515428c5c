/** Metric series transforms: smoothing, interpolation, the x-axis choice. */

export type Series = { key: string; steps: number[]; values: number[] };
export type XAxis = "timesteps" | "wall" | "iteration";

/**
 * Exponential moving average with TensorBoard's debiasing: the first points
 * are not pulled towards zero. `weight` in [0, 1): 0 returns the values.
 * Non-finite values are passed through and do not disturb the average.
 */
export function smooth(values: number[], weight: number): number[] {
  if (weight <= 0) return values.slice();
  const w = Math.min(weight, 0.999);
  let last = 0;
  let n = 0;
  return values.map((v) => {
    if (!Number.isFinite(v)) return v;
    last = last * w + (1 - w) * v;
    n += 1;
    return last / (1 - w ** n);
  });
}

/** Linear interpolation of `ys(xs)` at `x` (xs ascending); NaN outside the range. */
export function interpolate(xs: number[], ys: number[], x: number): number {
  const n = xs.length;
  if (n === 0 || x < xs[0] || x > xs[n - 1]) return NaN;
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (xs[mid] <= x) lo = mid;
    else hi = mid;
  }
  if (xs[lo] === x || hi === lo) return ys[lo];
  const t = (x - xs[lo]) / (xs[hi] - xs[lo]);
  return ys[lo] + t * (ys[hi] - ys[lo]);
}

/**
 * The x values of a series' steps: the iteration itself, or the run's
 * timesteps / wall seconds at that iteration (from `time/timesteps`,
 * `time/wall_s`, interpolated where a step has no exact point).
 */
export function xValues(
  steps: number[],
  axis: XAxis,
  clocks: { timesteps?: Series; wall?: Series },
): number[] {
  const clock = axis === "timesteps" ? clocks.timesteps : axis === "wall" ? clocks.wall : undefined;
  if (!clock || clock.steps.length === 0) return steps.slice();
  return steps.map((s) => interpolate(clock.steps, clock.values, s));
}

/** Append new points of a live update to known series (only steps after each end). */
export function mergeSeries(known: Series[], update: Series[]): Series[] {
  const byKey = new Map(known.map((s) => [s.key, s]));
  for (const u of update) {
    const old = byKey.get(u.key);
    if (!old) {
      byKey.set(u.key, { key: u.key, steps: u.steps.slice(), values: u.values.slice() });
      continue;
    }
    const end = old.steps.length ? old.steps[old.steps.length - 1] : -Infinity;
    const steps = old.steps.slice();
    const values = old.values.slice();
    u.steps.forEach((s, i) => {
      if (s > end) {
        steps.push(s);
        values.push(u.values[i]);
      }
    });
    byKey.set(u.key, { key: u.key, steps, values });
  }
  return [...byKey.values()];
}

/** Series by key, for lookups. */
export function byKey(series: Series[]): Record<string, Series> {
  return Object.fromEntries(series.map((s) => [s.key, s]));
}

/**
 * Curves with their own x values on one shared, sorted x array (what uPlot
 * draws): each curve has its y where it has a point at that x, else null.
 */
export function alignCurves(curves: { x: number[]; y: number[] }[]): (number | null)[][] {
  const xs = [...new Set(curves.flatMap((c) => c.x.filter(Number.isFinite)))].sort((a, b) => a - b);
  const index = new Map(xs.map((x, i) => [x, i]));
  const rows = curves.map((c) => {
    const row = new Array<number | null>(xs.length).fill(null);
    c.x.forEach((x, i) => {
      const at = index.get(x);
      if (at !== undefined && Number.isFinite(c.y[i])) row[at] = c.y[i];
    });
    return row;
  });
  return [xs, ...rows];
}

/** Statistics over seeds and runs: mean bands, score tables, histograms. */
import { interpolate } from "./series";

export type Curve = { x: number[]; y: number[] };
export type Band = { x: number[]; mean: number[]; lo: number[]; hi: number[]; n: number[] };

export function mean(values: number[]): number {
  return values.reduce((a, b) => a + b, 0) / values.length;
}

/** Population standard deviation (the paper's ± over seeds); 0 for one value. */
export function std(values: number[]): number {
  if (values.length < 2) return 0;
  const m = mean(values);
  return Math.sqrt(values.reduce((a, v) => a + (v - m) ** 2, 0) / values.length);
}

/**
 * Mean and a ±1 std band of several curves on a common x grid of `points`
 * values over the x range the curves share in part; at each x only curves
 * covering it count (`n` says how many). With `common`, the grid spans only
 * the range every curve covers: the mean stops where the shortest curve stops.
 */
export function meanBand(curves: Curve[], points = 100, { common = false } = {}): Band {
  const live = curves.filter((c) => c.x.length > 0);
  if (live.length === 0) return { x: [], mean: [], lo: [], hi: [], n: [] };
  const starts = live.map((c) => c.x[0]);
  const ends = live.map((c) => c.x[c.x.length - 1]);
  const x0 = common ? Math.max(...starts) : Math.min(...starts);
  const x1 = common ? Math.min(...ends) : Math.max(...ends);
  if (x1 < x0) return { x: [], mean: [], lo: [], hi: [], n: [] };
  const count = x1 > x0 ? points : 1;
  const band: Band = { x: [], mean: [], lo: [], hi: [], n: [] };
  for (let i = 0; i < count; i++) {
    const x = count === 1 ? x0 : x0 + ((x1 - x0) * i) / (count - 1);
    const ys = live.map((c) => interpolate(c.x, c.y, x)).filter(Number.isFinite);
    if (ys.length === 0) continue;
    const m = mean(ys);
    const s = std(ys);
    band.x.push(x);
    band.mean.push(m);
    band.lo.push(m - s);
    band.hi.push(m + s);
    band.n.push(ys.length);
  }
  return band;
}

/** Group items by a key, keeping first-seen order. */
export function groupBy<T>(items: T[], key: (item: T) => string): Map<string, T[]> {
  const out = new Map<string, T[]>();
  for (const item of items) {
    const k = key(item);
    const list = out.get(k);
    if (list) list.push(item);
    else out.set(k, [item]);
  }
  return out;
}

export type ScoreCell = { mean: number; std: number; n: number };
export type ScoreTable = { algos: string[]; envs: string[]; cells: Record<string, Record<string, ScoreCell>> };

/** Final scores as the paper's Table I: methods x tasks, mean ± std over runs. */
export function scoreTable(
  runs: { algo: string; env_id: string; score: number | null | undefined }[],
): ScoreTable {
  const scored = runs.filter((r) => typeof r.score === "number" && Number.isFinite(r.score));
  const algos = [...new Set(runs.map((r) => r.algo))];
  const envs = [...new Set(runs.map((r) => r.env_id))];
  const cells: ScoreTable["cells"] = {};
  for (const [algo, list] of groupBy(scored, (r) => r.algo)) {
    cells[algo] = {};
    for (const [env, group] of groupBy(list, (r) => r.env_id)) {
      const values = group.map((r) => r.score as number);
      cells[algo][env] = { mean: mean(values), std: std(values), n: values.length };
    }
  }
  return { algos, envs, cells };
}

export type Histogram = { edges: number[]; counts: number[] };

/** Counts of `values` in `bins` equal bins over [lo, hi] (the last bin is closed). */
export function histogram(values: number[], bins: number, lo = 0, hi = 1): Histogram {
  const counts = new Array<number>(bins).fill(0);
  const width = (hi - lo) / bins;
  for (const v of values) {
    if (!Number.isFinite(v) || v < lo || v > hi) continue;
    counts[Math.min(bins - 1, Math.floor((v - lo) / width))] += 1;
  }
  const edges = Array.from({ length: bins + 1 }, (_, i) => lo + i * width);
  return { edges, counts };
}

/**
 * Segment geometry: steps `[t0, t1)` of one trajectory, integers, `0 <= t0 < t1 <= length`.
 * Live segments of a trajectory never overlap (the service answers 409 otherwise),
 * whoever made them; moves and resizes here stop at the neighbours instead.
 */

export type Span = { t0: number; t1: number };

export type SegmentData = Span & {
  /** The segment's id on the service (every edit gives a new one). */
  id: number;
  trajectory: number;
  /** 1 optimal, 0 sub-optimal. */
  label: number;
};

const clamp = (x: number, lo: number, hi: number) => Math.min(Math.max(x, lo), hi);

/**
 * The steps a brush from chart position `a` to `b` covers: every step whose x lies in
 * `[min, max]`, at least the one under the pointer; null when outside the trajectory.
 */
export function brushToSpan(a: number, b: number, length: number): Span | null {
  if (length <= 0 || !Number.isFinite(a) || !Number.isFinite(b)) return null;
  const lo = Math.min(a, b);
  const hi = Math.max(a, b);
  if (hi < -0.5 || lo > length - 0.5) return null;
  let t0 = clamp(Math.ceil(lo), 0, length - 1);
  let t1 = clamp(Math.floor(hi) + 1, 1, length);
  if (t1 <= t0) {
    t0 = clamp(Math.round(lo), 0, length - 1);
    t1 = t0 + 1;
  }
  return { t0, t1 };
}

/** Whether two spans share a step (the service's overlap rule). */
export function overlaps(a: Span, b: Span): boolean {
  return a.t0 < b.t1 && b.t0 < a.t1;
}

/** The first segment of `others` (same trajectory) that `span` would overlap. */
export function firstOverlap(
  span: Span,
  others: readonly SegmentData[],
  ignoreId?: number,
): SegmentData | undefined {
  return others.find((o) => o.id !== ignoreId && overlaps(span, o));
}

/** The free gap `[lo, hi)` around `span` between its neighbours and the trajectory ends. */
export function freeGap(
  span: Span,
  others: readonly SegmentData[],
  length: number,
  ignoreId?: number,
): Span {
  let lo = 0;
  let hi = length;
  for (const o of others) {
    if (o.id === ignoreId) continue;
    if (o.t1 <= span.t0) lo = Math.max(lo, o.t1);
    else if (o.t0 >= span.t1) hi = Math.min(hi, o.t0);
  }
  return { t0: lo, t1: hi };
}

/** `span` shifted by `delta` steps, its width kept, stopped at the gap's edges. */
export function moveSpan(span: Span, delta: number, gap: Span): Span {
  const width = span.t1 - span.t0;
  const t0 = clamp(span.t0 + delta, gap.t0, gap.t1 - width);
  return { t0, t1: t0 + width };
}

/** `span` with its end moved by `delta` steps: at least one step wide, within the gap. */
export function resizeSpan(span: Span, delta: number, gap: Span): Span {
  return { t0: span.t0, t1: clamp(span.t1 + delta, span.t0 + 1, gap.t1) };
}

/** Steps covered by the segments (which never overlap). */
export function labeledSteps(segments: readonly Span[]): number {
  return segments.reduce((n, s) => n + (s.t1 - s.t0), 0);
}

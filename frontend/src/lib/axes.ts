/**
 * Axis tick labels and sizes for uPlot: every label is shown whole (its sign,
 * thousands separators, a k/M/G suffix for big values), the vertical axes are
 * as wide as their widest label, and the axis title sits beside the labels,
 * never over them.
 */
import type uPlot from "uplot";

const SUFFIXES: [number, string][] = [
  [1e9, "G"],
  [1e6, "M"],
];

/** Decimals needed to tell ticks `incr` apart (0 for whole steps). */
export function decimalsFor(incr: number): number {
  if (!Number.isFinite(incr) || incr <= 0) return 2;
  for (let d = 0; d <= 10; d++) {
    const scaled = incr * 10 ** d;
    if (Math.round(scaled) >= 1 && Math.abs(scaled - Math.round(scaled)) < 1e-6 * scaled) return d;
  }
  return 10;
}

/**
 * One tick label: `-1,600`, `250,000`, `1.25M`, `0.005`, `1e-7`.
 *
 * `incr` is the distance between ticks, so neighbours never print the same.
 * A minus sign is always kept (U+2212 is not used: `-` is what users copy).
 */
export function formatTick(value: number, incr: number): string {
  if (!Number.isFinite(value)) return "";
  if (Math.abs(value) < incr * 1e-9) value = 0;
  const abs = Math.abs(value);
  for (const [unit, suffix] of SUFFIXES) {
    if (abs >= unit) {
      const digits = Math.max(0, decimalsFor(incr / unit));
      return `${(value / unit).toLocaleString("en-US", { minimumFractionDigits: digits, maximumFractionDigits: digits })}${suffix}`;
    }
  }
  const digits = decimalsFor(incr);
  if (abs !== 0 && digits > 6) return value.toExponential(1);
  return value.toLocaleString("en-US", { minimumFractionDigits: digits, maximumFractionDigits: digits });
}

/** Labels of a log axis: each tick on its own (the increment is not constant). */
export function formatLogTick(value: number): string {
  if (!Number.isFinite(value)) return "";
  const abs = Math.abs(value);
  if (abs === 0) return "0";
  if (abs >= 1e6) return formatTick(value, abs / 100);
  if (abs >= 1) return value.toLocaleString("en-US", { maximumFractionDigits: 2 });
  if (abs >= 1e-4) return String(Number(value.toPrecision(2)));
  return value.toExponential(0);
}

/** uPlot `values` callback built on `formatTick`. */
export function tickValues(log = false): uPlot.Axis.DynamicValues {
  return (_u, splits, _axis, _space, incr) =>
    splits.map((v) => (v === null || v === undefined ? "" : log ? formatLogTick(v) : formatTick(v, incr)));
}

/** Widest of the labels, in CSS pixels, measured with `measure`. */
export function widest(values: (string | null)[] | null, measure: (text: string) => number): number {
  let w = 0;
  for (const v of values ?? []) if (v) w = Math.max(w, measure(v));
  return w;
}

/**
 * uPlot `size` callback of a vertical axis: tick length + gap + the widest
 * label, so labels such as `-1,600` are never cut.
 */
export const verticalAxisSize: uPlot.Axis.Size = (u, values, axisIdx, cycleNum) => {
  const axis = u.axes[axisIdx];
  const known = (axis as { _size?: number })._size;
  if (cycleNum > 1 && known) return known;
  const ticks = (axis.ticks as { size?: number } | undefined)?.size ?? 10;
  const gap = axis.gap ?? 5;
  const font = (axis.font as unknown as [string, number] | undefined)?.[0];
  const ratio = typeof devicePixelRatio === "number" ? devicePixelRatio : 1;
  const width = widest(values as string[] | null, (text) => {
    if (font) u.ctx.font = font;
    return u.ctx.measureText(text).width / ratio;
  });
  return Math.ceil(ticks + gap + width + 4);
};

/** The page's ink and line colours (CSS variables), for what uPlot draws on canvas. */
export function themeColors(): { ink: string; line: string } {
  if (typeof document === "undefined" || typeof getComputedStyle !== "function") return { ink: "#1d2330", line: "#d9dde5" };
  const style = getComputedStyle(document.documentElement);
  return {
    ink: style.getPropertyValue("--ink").trim() || "#1d2330",
    line: style.getPropertyValue("--line").trim() || "#d9dde5",
  };
}

/** The options of one axis: whole labels, its title beside them, the theme's colours. */
export function axisOptions(base: uPlot.Axis, vertical: boolean, log = false): uPlot.Axis {
  const { ink, line } = themeColors();
  return {
    stroke: ink,
    ...base,
    grid: { stroke: line, width: 1, ...(base.grid ?? {}) },
    ticks: { stroke: line, width: 1, ...(base.ticks ?? {}) },
    values: tickValues(log),
    labelSize: base.label ? 18 : 0,
    labelGap: 2,
    ...(vertical ? { size: verticalAxisSize } : { space: 70, size: 40 }),
  };
}

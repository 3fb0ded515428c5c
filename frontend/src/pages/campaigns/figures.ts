/** Pure helpers of the agreement panel: how to read a kappa, and bar geometry. */

/** Landis and Koch's words for a kappa (or alpha) value. */
export function strength(kappa: number | null | undefined): string {
  if (kappa === null || kappa === undefined) return "undefined";
  if (kappa < 0) return "poor";
  if (kappa <= 0.2) return "slight";
  if (kappa <= 0.4) return "fair";
  if (kappa <= 0.6) return "moderate";
  if (kappa <= 0.8) return "substantial";
  return "almost perfect";
}

/** A cell colour for a kappa in [-1, 1]: red below 0, white at 0, green at 1. */
export function kappaColor(kappa: number | null | undefined): string {
  if (kappa === null || kappa === undefined) return "transparent";
  const k = Math.max(-1, Math.min(1, kappa));
  if (k < 0) return `rgba(196, 50, 28, ${(-k * 0.6).toFixed(2)})`;
  return `rgba(29, 138, 74, ${(k * 0.6).toFixed(2)})`;
}

/** Bar widths in pixels for shares in [0, 1] (null: no bar). */
export function barWidths(values: (number | null)[], width: number): number[] {
  return values.map((v) => (v === null ? 0 : Math.round(Math.max(0, Math.min(1, v)) * width)));
}

export const pct = (x: number | null | undefined) =>
  x === null || x === undefined ? "–" : `${(100 * x).toFixed(1)} %`;

export const num = (x: number | null | undefined) =>
  x === null || x === undefined ? "–" : x.toFixed(3);

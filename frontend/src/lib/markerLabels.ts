/**
 * Where the labels of a chart's vertical markers go so that none overlaps
 * another: each label sits right of its line (left of it at the plot's right
 * edge) in the first row, top down, where it clears the labels already there;
 * a label that fits in none of `rows` rows is left off (its line stays).
 */

export type LabelBox = { index: number; left: number; row: number; width: number };

export function placeLabels(
  xs: number[],
  widths: number[],
  { right, rows = 3, pad = 3, gap = 4 }: { right: number; rows?: number; pad?: number; gap?: number },
): LabelBox[] {
  const order = xs.map((_, i) => i).sort((a, b) => xs[a] - xs[b]);
  const taken: [number, number][][] = Array.from({ length: rows }, () => []);
  const out: LabelBox[] = [];
  for (const i of order) {
    const width = widths[i];
    const left = xs[i] + pad + width <= right ? xs[i] + pad : xs[i] - pad - width;
    const row = taken.findIndex((spans) => spans.every(([a, b]) => left >= b + gap || left + width + gap <= a));
    if (row < 0) continue;
    taken[row].push([left, left + width]);
    out.push({ index: i, left, row, width });
  }
  return out.sort((a, b) => a.index - b.index);
}

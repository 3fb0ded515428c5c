// @vitest-environment node
import { describe, expect, it } from "vitest";
import { placeLabels, type LabelBox } from "./markerLabels";

const overlap = (a: LabelBox, b: LabelBox) => a.row === b.row && a.left < b.left + b.width && b.left < a.left + a.width;

describe("placeLabels", () => {
  it("puts close labels in rows below each other (no 'risinsteady')", () => {
    const boxes = placeLabels([100, 110, 400], [40, 40, 40], { right: 600 });
    expect(boxes.map((b) => [b.row, b.left])).toEqual([
      [0, 103],
      [1, 113],
      [0, 403],
    ]);
  });

  it("leaves off labels that fit in no row and never overlaps", () => {
    const xs = Array.from({ length: 20 }, (_, i) => 100 + i * 5);
    const boxes = placeLabels(xs, xs.map(() => 40), { right: 600, rows: 3 });
    expect(boxes).toHaveLength(8); // of 20: three rows of labels 40 px wide over 95 px
    for (const a of boxes) for (const b of boxes) if (a !== b) expect(overlap(a, b)).toBe(false);
  });

  it("draws a label left of its line at the right edge", () => {
    expect(placeLabels([590], [40], { right: 600 })[0].left).toBe(547);
  });
});

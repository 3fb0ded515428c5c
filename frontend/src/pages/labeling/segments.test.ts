import { describe, expect, it } from "vitest";
import {
  brushToSpan,
  firstOverlap,
  freeGap,
  labeledSteps,
  moveSpan,
  overlaps,
  resizeSpan,
  type SegmentData,
} from "./segments";

const seg = (id: number, t0: number, t1: number, label = 1): SegmentData => ({
  id,
  trajectory: 0,
  t0,
  t1,
  label,
});

describe("brushToSpan", () => {
  it("covers every step whose x lies in the brushed range", () => {
    expect(brushToSpan(10.2, 20.7, 200)).toEqual({ t0: 11, t1: 21 });
    expect(brushToSpan(20.7, 10.2, 200)).toEqual({ t0: 11, t1: 21 });
    expect(brushToSpan(10, 20, 200)).toEqual({ t0: 10, t1: 21 });
  });
  it("labels at least the step under a click", () => {
    expect(brushToSpan(7, 7, 200)).toEqual({ t0: 7, t1: 8 });
    expect(brushToSpan(7.3, 7.6, 200)).toEqual({ t0: 7, t1: 8 });
  });
  it("clamps to the trajectory and refuses a range outside it", () => {
    expect(brushToSpan(-30, 5.5, 200)).toEqual({ t0: 0, t1: 6 });
    expect(brushToSpan(190, 400, 200)).toEqual({ t0: 190, t1: 200 });
    expect(brushToSpan(-9, -3, 200)).toBeNull();
    expect(brushToSpan(250, 260, 200)).toBeNull();
    expect(brushToSpan(1, 2, 0)).toBeNull();
    expect(brushToSpan(Number.NaN, 2, 10)).toBeNull();
  });
});

describe("overlap rules (the service's)", () => {
  it("touching spans do not overlap, shared steps do", () => {
    expect(overlaps({ t0: 0, t1: 10 }, { t0: 10, t1: 20 })).toBe(false);
    expect(overlaps({ t0: 0, t1: 11 }, { t0: 10, t1: 20 })).toBe(true);
    expect(overlaps({ t0: 12, t1: 13 }, { t0: 10, t1: 20 })).toBe(true);
  });
  it("finds the segment in the way, ignoring the one being edited", () => {
    const others = [seg(1, 0, 10), seg(2, 20, 30)];
    expect(firstOverlap({ t0: 5, t1: 25 }, others)?.id).toBe(1);
    expect(firstOverlap({ t0: 5, t1: 25 }, others, 1)?.id).toBe(2);
    expect(firstOverlap({ t0: 10, t1: 20 }, others)).toBeUndefined();
  });
});

describe("move and resize", () => {
  const others = [seg(1, 0, 10), seg(2, 20, 30), seg(3, 50, 60)];
  const gap = freeGap(others[1], others, 100, 2);

  it("the free gap lies between the neighbours", () => {
    expect(gap).toEqual({ t0: 10, t1: 50 });
    expect(freeGap({ t0: 70, t1: 80 }, others, 100)).toEqual({ t0: 60, t1: 100 });
  });
  it("moves keep the width and stop at a neighbour or an end", () => {
    expect(moveSpan({ t0: 20, t1: 30 }, 5, gap)).toEqual({ t0: 25, t1: 35 });
    expect(moveSpan({ t0: 20, t1: 30 }, -50, gap)).toEqual({ t0: 10, t1: 20 });
    expect(moveSpan({ t0: 20, t1: 30 }, 50, gap)).toEqual({ t0: 40, t1: 50 });
    expect(moveSpan({ t0: 90, t1: 100 }, 1, { t0: 60, t1: 100 })).toEqual({
      t0: 90,
      t1: 100,
    });
  });
  it("resizes move the end, at least one step wide, within the gap", () => {
    expect(resizeSpan({ t0: 20, t1: 30 }, 1, gap)).toEqual({ t0: 20, t1: 31 });
    expect(resizeSpan({ t0: 20, t1: 30 }, -15, gap)).toEqual({ t0: 20, t1: 21 });
    expect(resizeSpan({ t0: 20, t1: 30 }, 40, gap)).toEqual({ t0: 20, t1: 50 });
  });
  it("counts labeled steps", () => {
    expect(labeledSteps(others)).toBe(30);
  });
});

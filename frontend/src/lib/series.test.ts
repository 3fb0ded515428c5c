// @vitest-environment node
import { describe, expect, it } from "vitest";
import { alignCurves, interpolate, mergeSeries, smooth, xValues } from "./series";

describe("smooth", () => {
  it("returns the values unchanged at weight 0", () => {
    expect(smooth([1, 5, 3], 0)).toEqual([1, 5, 3]);
  });

  it("is a debiased EMA: a constant stays constant from the first point", () => {
    expect(smooth([4, 4, 4, 4], 0.9).map((v) => +v.toFixed(12))).toEqual([4, 4, 4, 4]);
  });

  it("follows TensorBoard's formula", () => {
    const out = smooth([0, 10], 0.5);
    // last = 0.5*0 + 0.5*0 = 0 -> 0/(1-0.5) = 0; last = 0.5*0 + 0.5*10 = 5 -> 5/(1-0.25)
    expect(out[0]).toBe(0);
    expect(out[1]).toBeCloseTo(6.6667, 4);
  });

  it("passes non-finite values through without poisoning the average", () => {
    const out = smooth([2, NaN, 2], 0.8);
    expect(out[1]).toBeNaN();
    expect(out[2]).toBeCloseTo(2, 10);
  });
});

describe("interpolate and xValues", () => {
  it("interpolates linearly inside and is NaN outside", () => {
    expect(interpolate([0, 10], [0, 100], 2.5)).toBe(25);
    expect(interpolate([0, 10], [0, 100], 10)).toBe(100);
    expect(interpolate([0, 10], [0, 100], 11)).toBeNaN();
  });

  it("maps iterations to timesteps and wall seconds", () => {
    const timesteps = { key: "time/timesteps", steps: [0, 1, 2], values: [1024, 2048, 3072] };
    const wall = { key: "time/wall_s", steps: [0, 2], values: [3, 7] };
    expect(xValues([1, 2], "timesteps", { timesteps, wall })).toEqual([2048, 3072]);
    expect(xValues([1], "wall", { timesteps, wall })).toEqual([5]);
    expect(xValues([1, 2], "iteration", { timesteps })).toEqual([1, 2]);
    expect(xValues([1, 2], "timesteps", {})).toEqual([1, 2]);
  });
});

describe("mergeSeries", () => {
  it("appends only steps after each series' end and adds new keys", () => {
    const known = [{ key: "a", steps: [0, 1], values: [1, 2] }];
    const merged = mergeSeries(known, [
      { key: "a", steps: [1, 2], values: [99, 3] },
      { key: "b", steps: [2], values: [7] },
    ]);
    expect(merged).toEqual([
      { key: "a", steps: [0, 1, 2], values: [1, 2, 3] },
      { key: "b", steps: [2], values: [7] },
    ]);
    expect(known[0].steps).toEqual([0, 1]);
  });
});

describe("alignCurves", () => {
  it("puts curves on the union of their x values with nulls where absent", () => {
    expect(
      alignCurves([
        { x: [0, 2], y: [1, 3] },
        { x: [1, 2], y: [5, NaN] },
      ]),
    ).toEqual([
      [0, 1, 2],
      [1, null, 3],
      [null, 5, null],
    ]);
  });
});

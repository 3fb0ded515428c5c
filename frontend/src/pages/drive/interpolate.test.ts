import { describe, expect, it } from "vitest";
import { angleDelta, interpolatePose } from "./interpolate";

describe("interpolatePose", () => {
  it("moves linearly and stops at the newest pose", () => {
    expect(interpolatePose([0, 0, 0], [10, -4, 1], 0.5)).toEqual([5, -2, 0.5]);
    expect(interpolatePose([0, 0, 0], [10, -4, 1], 3)).toEqual([10, -4, 1]);
    expect(interpolatePose(null, [1, 2, 3], 0)).toEqual([1, 2, 3]);
  });

  it("turns the short way across +-pi", () => {
    expect(angleDelta(3.0, -3.0)).toBeCloseTo(2 * Math.PI - 6, 12);
    const [, , heading] = interpolatePose([0, 0, 3.0], [0, 0, -3.0], 0.5);
    expect(Math.abs(heading)).toBeGreaterThan(3.0);
  });
});

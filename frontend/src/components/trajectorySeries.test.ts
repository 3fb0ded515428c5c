import { describe, expect, it } from "vitest";
import { defaultSeries, pickSeries, seriesOptions, type TrajectoryArrays } from "./trajectorySeries";

const arrays: TrajectoryArrays = {
  index: 0,
  stride: 1,
  steps: [0, 1, 2],
  obs: [
    [1, 10],
    [2, 20],
    [3, 30],
  ],
  acts: [[0.5], [-0.5], [0]],
  rews: [-1, -2, -3],
  confidence: null,
};

describe("trajectory series", () => {
  it("offers the reward, every action and observation dimension", () => {
    expect(seriesOptions(arrays).map((o) => o.key)).toEqual(["rews", "acts.0", "obs.0", "obs.1"]);
    expect(seriesOptions({ ...arrays, rews: null })[0].label).toBe("action 0");
  });
  it("picks columns in a stable order", () => {
    const picked = pickSeries(arrays, ["obs.1", "rews", "nope"]);
    expect(picked).toEqual([
      { label: "reward", values: [-1, -2, -3] },
      { label: "observation 1", values: [10, 20, 30] },
    ]);
  });
  it("starts with the reward, or the first action without one", () => {
    expect(defaultSeries(arrays)).toEqual(["rews"]);
    expect(defaultSeries({ ...arrays, rews: null })).toEqual(["acts.0"]);
  });
});

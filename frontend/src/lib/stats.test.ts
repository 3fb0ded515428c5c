// @vitest-environment node
import { describe, expect, it } from "vitest";
import { histogram, meanBand, scoreTable, std } from "./stats";

describe("meanBand", () => {
  it("averages curves on a common grid with a ±1 std band", () => {
    const band = meanBand(
      [
        { x: [0, 10], y: [0, 10] },
        { x: [0, 10], y: [2, 30] },
      ],
      3,
    );
    expect(band.x).toEqual([0, 5, 10]);
    expect(band.mean).toEqual([1, 10.5, 20]);
    expect(band.hi.map((v, i) => v - band.mean[i])).toEqual([1, 5.5, 10]);
    expect(band.lo.map((v, i) => band.mean[i] - v)).toEqual([1, 5.5, 10]);
    expect(band.n).toEqual([2, 2, 2]);
  });

  it("counts only the curves that reach an x (seeds of different lengths)", () => {
    const band = meanBand(
      [
        { x: [0, 10], y: [0, 10] },
        { x: [0, 5], y: [4, 4] },
      ],
      3,
    );
    expect(band.n).toEqual([2, 2, 1]);
    expect(band.mean[2]).toBe(10);
    expect(band.hi[2]).toBe(10);
  });

  it("stops where the shortest curve stops with `common`", () => {
    const band = meanBand(
      [
        { x: [0, 10], y: [0, 10] },
        { x: [0, 5], y: [4, 4] },
      ],
      3,
      { common: true },
    );
    expect(band.x).toEqual([0, 2.5, 5]);
    expect(band.n).toEqual([2, 2, 2]);
    expect(band.mean[2]).toBe(4.5);
  });

  it("is empty without data", () => {
    expect(meanBand([{ x: [], y: [] }]).x).toEqual([]);
  });
});

describe("scoreTable", () => {
  it("gives mean ± std per method and task, ignoring runs without a score", () => {
    const table = scoreTable([
      { algo: "pcail", env_id: "Hopper-v5", score: 3000 },
      { algo: "pcail", env_id: "Hopper-v5", score: 3200 },
      { algo: "gail", env_id: "Hopper-v5", score: 1000 },
      { algo: "gail", env_id: "Pendulum-v1", score: null },
    ]);
    expect(table.algos).toEqual(["pcail", "gail"]);
    expect(table.envs).toEqual(["Hopper-v5", "Pendulum-v1"]);
    expect(table.cells.pcail["Hopper-v5"]).toEqual({ mean: 3100, std: 100, n: 2 });
    expect(table.cells.gail["Hopper-v5"]).toEqual({ mean: 1000, std: 0, n: 1 });
    expect(table.cells.gail["Pendulum-v1"]).toBeUndefined();
  });

  it("uses the population std over seeds", () => {
    expect(std([1, 3])).toBe(1);
  });
});

describe("histogram", () => {
  it("bins values in [lo, hi] with the top edge in the last bin", () => {
    const h = histogram([0, 0.1, 0.5, 0.99, 1, 1.5, NaN], 4);
    expect(h.edges).toEqual([0, 0.25, 0.5, 0.75, 1]);
    expect(h.counts).toEqual([2, 0, 1, 2]);
  });
});

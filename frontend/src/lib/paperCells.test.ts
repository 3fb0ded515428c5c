import { describe, expect, it } from "vitest";
import { cellLabel, cellOf, storedText, type PaperCell } from "./paperCells";

const cell = {
  cell: "pendulum-pngail/pcail/lf200",
  method: "pcail",
  env_id: "Pendulum-v1",
  dataset_key: "pendulum-pngail",
  dataset_title: "PN-GAIL",
  dataset_name: "suite/pendulum-pngail",
  dataset_id: 3,
  label_fraction: 0.2,
  total_timesteps: 614400,
  iterations: 300,
  config: {},
  results: [
    { seed: 0, score: -300, timesteps: 614400, wall_s: 1 },
    { seed: 1, score: -340, timesteps: 614400, wall_s: 1 },
  ],
  earlier_results: [],
  score_mean: -320,
  score_std: 20,
} as PaperCell;

describe("paper cells", () => {
  it("finds the cell of a run by its tag", () => {
    expect(cellOf(["x", "paper-cell:hopper-2iwil/gail/nolabels"])).toBe("hopper-2iwil/gail/nolabels");
    expect(cellOf(["paper-core"])).toBeNull();
  });
  it("says the stored result with its spread and seeds", () => {
    expect(storedText(cell)).toBe("-320.0 ± 20.00 std over 2 seeds");
    expect(storedText({ ...cell, score_mean: null, results: [] })).toBe("no stored result yet");
    expect(storedText({ ...cell, results: [cell.results[0]], score_mean: -300, score_std: null })).toBe("-300.0 over 1 seed");
  });
  it("names seeds made under earlier settings apart from the mean", () => {
    const earlier = [{ seed: 2, score: -900, timesteps: 4096, wall_s: 1 }];
    expect(storedText({ ...cell, earlier_results: earlier })).toBe(
      "-320.0 ± 20.00 std over 2 seeds; 1 seed made under earlier settings left out",
    );
    expect(storedText({ ...cell, results: [], score_mean: null, score_std: null, earlier_results: earlier })).toBe(
      "no current result (1 seed made under earlier settings)",
    );
  });
  it("labels a cell with its budget and labels", () => {
    expect(cellLabel(cell)).toContain("614,400 steps · 20 % labeled");
    expect(cellLabel({ ...cell, label_fraction: null })).toContain("no labels");
  });
});

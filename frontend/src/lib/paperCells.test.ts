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
  score_mean: -320,
  score_std: 20,
} as PaperCell;

describe("paper cells", () => {
  it("finds the cell of a run by its tag", () => {
    expect(cellOf(["x", "paper-cell:hopper-2iwil/gail/nolabels"])).toBe("hopper-2iwil/gail/nolabels");
    expect(cellOf(["paper-core"])).toBeNull();
  });
  it("says the stored result with its spread and seeds", () => {
    expect(storedText(cell)).toBe("-320.0 ± 20.00 over 2 seeds");
    expect(storedText({ ...cell, score_mean: null, results: [] })).toBe("no stored result yet");
  });
  it("labels a cell with its budget and labels", () => {
    expect(cellLabel(cell)).toContain("614,400 steps · 20 % labeled");
    expect(cellLabel({ ...cell, label_fraction: null })).toContain("no labels");
  });
});

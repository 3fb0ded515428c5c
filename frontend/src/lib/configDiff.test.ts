import { describe, expect, it } from "vitest";
import { configDiff, flatten } from "./configDiff";

describe("config diff", () => {
  it("flattens nested configs", () => {
    expect(flatten({ a: 1, ppo: { n_steps: 64, lr: 0.001 }, tags: ["x"] })).toEqual({
      a: "1",
      "ppo.n_steps": "64",
      "ppo.lr": "0.001",
      tags: '["x"]',
    });
  });
  it("keeps only the fields that differ, missing ones as null", () => {
    const rows = configDiff([
      { algo: "pcail", seed: 0, ppo: { n_steps: 64 } },
      { algo: "gail", seed: 0, ppo: { n_steps: 64 }, label_fraction: 0.2 },
    ]);
    expect(rows).toEqual([
      { key: "algo", values: ['"pcail"', '"gail"'] },
      { key: "label_fraction", values: [null, "0.2"] },
    ]);
    expect(configDiff([{ a: 1 }, { a: 1 }], { all: true })).toEqual([{ key: "a", values: ["1", "1"] }]);
  });
});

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
      { key: "algo", values: ['"pcail"', '"gail"'], read: [true, true] },
      { key: "label_fraction", values: [null, "0.2"], read: [true, true] },
    ]);
    expect(configDiff([{ a: 1 }, { a: 1 }], { all: true })).toEqual([{ key: "a", values: ["1", "1"], read: [true, true] }]);
  });
  it("compares a field only between the runs whose method reads it", () => {
    const pcail = (key: string) => key !== "params.disc_lr_unused";
    const gail = (key: string) => !key.startsWith("params.window");
    const configs = [
      { algo: "pcail", params: { window: 5, disc_lr: 1e-4 } },
      { algo: "gail", params: { window: 9, disc_lr: 1e-4 } },
      { algo: "gail", params: { window: 7, disc_lr: 3e-4 } },
    ];
    const rows = configDiff(configs, { reads: [pcail, gail, gail] });
    expect(rows.map((r) => r.key)).toEqual(["algo", "params.disc_lr"]);
    const window = configDiff(configs, { all: true, reads: [pcail, gail, gail] }).find((r) => r.key === "params.window");
    expect(window?.read).toEqual([true, false, false]);
    expect(configDiff(configs.slice(0, 2), { reads: [pcail, gail] }).map((r) => r.key)).toEqual(["algo"]);
  });
});

// @vitest-environment node
import { describe, expect, it } from "vitest";
import type { RunPublic, Schemas } from "../../api/client";
import { mismatchMessage, parseIds, poolRuns, readsField, scoreSettings, splitMessage } from "./comparable";

const field = (name: string, value: unknown = null) => ({ name, default: value }) as Schemas["ConfigField"];
const METHODS = [
  { name: "pcail", reads_labels: true, needs_next_obs: false, fields: [field("total_timesteps", 1000000), field("label_fraction", 0.2), field("params.window")] },
  { name: "gail", reads_labels: false, needs_next_obs: false, fields: [field("total_timesteps", 1000000), field("label_fraction", 0.2), field("params.disc_lr")] },
] as Schemas["AlgorithmPublic"][];
const run = (id: number, algo: string, config: Record<string, unknown> = {}, over: Partial<RunPublic> = {}) =>
  ({ id, algo, env_id: "Pendulum-v1", tags: [], dataset_id: 1, label_set_id: null, config: { dataset: "/srv/p.npz", ...config }, ...over }) as unknown as RunPublic;
const settingsOf = (r: RunPublic) => scoreSettings(r, METHODS.find((m) => m.name === r.algo));

describe("scoreSettings", () => {
  it("reads the budget, dataset and labels, with the method's defaults", () => {
    expect(settingsOf(run(1, "pcail", { total_timesteps: 8192, label_fraction: 0.05 }))).toEqual({
      dataset: "p.npz (#1)",
      budget: "8,192 steps",
      labels: "5 % simulated",
    });
    expect(settingsOf(run(2, "pcail", {}, { label_set_id: 7 })).labels).toBe("label set 7");
    expect(settingsOf(run(3, "gail", { label_fraction: 0.5 }))).toEqual({ dataset: "p.npz (#1)", budget: "1,000,000 steps", labels: "no labels" });
  });
  it("names the dataset by its registered name when it is known", () => {
    const names = new Map([[1, "suite/pendulum-pngail"]]);
    expect(scoreSettings(run(1, "gail"), METHODS[1], names).dataset).toBe("suite/pendulum-pngail");
    expect(scoreSettings(run(2, "gail", {}, { dataset_id: 5 }), METHODS[1], names).dataset).toBe("p.npz (#5)");
  });
});

describe("poolRuns", () => {
  it("pools a group only over runs of the same budget, and says which went apart", () => {
    const runs = [run(1, "gail", { total_timesteps: 8192 }), run(2, "gail", { total_timesteps: 8192 }), run(3, "gail", { total_timesteps: 81920 }), run(4, "pcail", { total_timesteps: 8192 })];
    const { pools, splits } = poolRuns(runs, (r) => [r.algo], settingsOf);
    expect(pools.map((p) => [p.name, p.runs.map((r) => r.id)])).toEqual([
      ["gail (budget 8,192 steps)", [1, 2]],
      ["gail (budget 81,920 steps)", [3]],
      ["pcail", [4]],
    ]);
    expect(splits).toHaveLength(1);
    expect(splitMessage(splits[0])).toBe(
      "gail: run 3 (budget 81,920 steps) is not pooled with runs 1, 2 (budget 8,192 steps): the budget differs.",
    );
    expect(mismatchMessage("Pendulum-v1", pools)).toBe(
      "On Pendulum-v1 the groups differ in budget (8,192 steps / 81,920 steps): their scores are not comparable as they stand.",
    );
  });

  it("keeps apart label fractions of a label-reading method but not of one that reads none", () => {
    const runs = [run(1, "pcail", { label_fraction: 0.2 }), run(2, "pcail", { label_fraction: 0.5 }), run(3, "gail", { label_fraction: 0.2 }), run(4, "gail", { label_fraction: 0.5 })];
    const { pools, splits } = poolRuns(runs, (r) => [r.algo], settingsOf);
    expect(pools.map((p) => p.name)).toEqual(["pcail (20 % simulated)", "pcail (50 % simulated)", "gail"]);
    expect(splits.map((s) => s.differ)).toEqual([["labels"]]);
    expect(mismatchMessage("Pendulum-v1", pools)).toBeNull();
  });

  it("keeps apart runs on other datasets", () => {
    const runs = [run(1, "gail"), run(2, "gail", { dataset: "/srv/q.npz" }, { dataset_id: 2 })];
    const { splits } = poolRuns(runs, (r) => [r.algo], settingsOf);
    expect(splitMessage(splits[0])).toContain("the dataset differs");
  });
});

describe("readsField", () => {
  it("says a method reads its own params and the run fields, not another method's params", () => {
    const gail = readsField(METHODS, "gail");
    expect(gail("params.window")).toBe(false);
    expect(gail("params.disc_lr")).toBe(true);
    expect(gail("total_timesteps")).toBe(true);
    expect(gail("label_fraction")).toBe(false);
    expect(readsField(METHODS, "pcail")("label_fraction")).toBe(true);
    expect(gail("ppo.n_steps")).toBe(true); // no method lists it here: read
  });
});

describe("parseIds", () => {
  it("keeps the ids and reports what is not one", () => {
    expect(parseIds("3, 1,x, 3 -2 0 1.5")).toEqual({ ids: [3, 1], bad: ["x", "-2", "0", "1.5"] });
    expect(parseIds("")).toEqual({ ids: [], bad: [] });
  });
});

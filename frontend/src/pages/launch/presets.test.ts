import { describe, expect, it } from "vitest";
import { defaultDataset, expectedText, iterationsOf, scheduleWarning, type TaskPresets } from "./presets";

const hopper: TaskPresets = {
  env_id: "Hopper-v5",
  steps_per_s: 808,
  speed_source: "measured 2026-12-16",
  steps_per_iteration: 2048,
  schedule_window: 100,
  presets: [],
};

describe("launch presets", () => {
  it("count iterations from the PPO values and say how long the run takes", () => {
    const values = { total_timesteps: "145408", "ppo.n_envs": "1", "ppo.n_steps": "2048" };
    expect(iterationsOf(values, hopper)).toBe(71);
    expect(expectedText(values, hopper)).toBe("about 3m 00s of training at 808 steps/s (measured 2026-12-16)");
  });
  it("warn when PCAIL's schedule cannot act", () => {
    const short = { total_timesteps: "145408", "ppo.n_envs": "1", "ppo.n_steps": "2048", "params.window": "100" };
    expect(scheduleWarning("pcail", short, hopper)).toMatch(/^This run has 71 iterations; .* window of 100 iterations/);
    expect(scheduleWarning("gail", short, hopper)).toBeNull();
    expect(scheduleWarning("pcail", { ...short, total_timesteps: "409600" }, hopper)).toBeNull();
    expect(scheduleWarning("pcail", { ...short, "params.window": "20" }, hopper)).toBeNull();
  });
  it("default to the task's bundled dataset", () => {
    const sets = [
      { id: 3, env_id: "Pendulum-v1", source: "upload" },
      { id: 1, env_id: "Pendulum-v1", source: "bundled" },
      { id: 2, env_id: "Hopper-v5", source: "upload" },
    ];
    expect(defaultDataset(sets, "Pendulum-v1")?.id).toBe(1);
    expect(defaultDataset(sets, "Hopper-v5")?.id).toBe(2);
    expect(defaultDataset(sets, "Ant-v5")).toBeUndefined();
  });
});

// @vitest-environment node
import { describe, expect, it } from "vitest";
import { versionRows } from "./versions";

describe("a run's recorded versions", () => {
  it("lists the project, its commit and the packages in a fixed order", () => {
    const rows = versionRows({
      mujoco: "3.3.0",
      pcail: "0.2.0",
      git_commit: "0123abcd",
      git_dirty: true,
      torch: "2.13.0",
      gymnasium: "1.2.0",
      "stable-baselines3": "2.7.0",
      python: "3.11.7",
      numpy: null,
    });
    expect(rows).toEqual([
      ["pcail", "0.2.0"],
      ["git commit", "0123abcd (modified)"],
      ["Python", "3.11.7"],
      ["torch", "2.13.0"],
      ["stable-baselines3", "2.7.0"],
      ["gymnasium", "1.2.0"],
      ["mujoco", "3.3.0"],
    ]);
  });

  it("says when there is no commit, and reads nothing from a non-object", () => {
    expect(versionRows({ pcail: "0.2.0", git_commit: null, git_dirty: null })).toEqual([
      ["pcail", "0.2.0"],
      ["git commit", "none (an installed package)"],
    ]);
    expect(versionRows("<html>")).toEqual([]);
    expect(versionRows(null)).toEqual([]);
  });
});

import { describe, expect, it } from "vitest";
import type { RunPublic } from "../../api/client";
import { groupsOf } from "./groups";
const run = (id: number, config: Record<string, unknown>, tags: string[] = []) =>
  ({ id, algo: "gail", tags, config }) as unknown as RunPublic;

describe("groupsOf", () => {
  it("groups by the value of any config field, as a sweep varied it", () => {
    const a = run(1, { params: { disc_lr: 0.0001 }, ppo: { n_steps: 256 } });
    const b = run(2, { params: { disc_lr: 0.0003 }, ppo: { n_steps: 256 } });
    expect(groupsOf(a, "field", "params.disc_lr")).toEqual(["params.disc_lr=0.0001"]);
    expect(groupsOf(b, "field", "params.disc_lr")).toEqual(["params.disc_lr=0.0003"]);
    expect(groupsOf(a, "field", "ppo.n_steps")).toEqual(groupsOf(b, "field", "ppo.n_steps"));
    expect(groupsOf(a, "field", "params.nope")).toEqual(["params.nope=(unset)"]);
    expect(groupsOf(a, "algo")).toEqual(["gail"]);
    expect(groupsOf(run(3, {}, ["x"]), "tag")).toEqual(["x"]);
  });
});

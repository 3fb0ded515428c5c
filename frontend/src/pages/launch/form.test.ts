// @vitest-environment node
import { describe, expect, it } from "vitest";
import { buildConfig, initialValues, parseSeeds, parseSweptFields, problem, problems, type ConfigField } from "./form";

const f = (over: Partial<ConfigField>): ConfigField => ({
  name: "x",
  group: "config",
  type: "int",
  default: 1,
  doc: "",
  required: false,
  nullable: false,
  choices: null,
  minimum: null,
  maximum: null,
  exclusive_minimum: false,
  ...over,
});

describe("field checks mirror the server's", () => {
  it("explains numbers out of range, non-numbers and fractions for ints", () => {
    const steps = f({ name: "total_timesteps", minimum: 1 });
    expect(problem(steps, "0")).toBe("must be >= 1, got 0");
    expect(problem(steps, "abc")).toBe('must be a number, got "abc"');
    expect(problem(steps, "2.5")).toBe("must be a whole number, got 2.5");
    expect(problem(steps, "")).toBe("a value is required");
    expect(problem(steps, "300")).toBeNull();
  });

  it("knows exclusive minimums, maximums, choices and booleans", () => {
    const lr = f({ name: "params.disc_lr", type: "float", minimum: 0, exclusive_minimum: true });
    expect(problem(lr, "0")).toBe("must be > 0, got 0");
    expect(problem(lr, "1e-4")).toBeNull();
    const frac = f({ name: "label_fraction", type: "float", minimum: 0, maximum: 1 });
    expect(problem(frac, "1.5")).toBe("must be <= 1, got 1.5");
    const device = f({ name: "device", type: "Literal", choices: ["auto", "cpu"] });
    expect(problem(device, "gpu")).toBe("choose one of auto, cpu");
    expect(problem(f({ type: "bool" }), "yes")).toBe("true or false");
    expect(problem(f({ type: "str | None", nullable: true }), "")).toBeNull();
  });

  it("takes a nullable number as a number or as empty (the task's default)", () => {
    const penalty = f({ name: "params.disc_grad_penalty", group: "params", type: "float | None", nullable: true, default: null, minimum: 0 });
    expect(problem(penalty, "")).toBeNull();
    expect(problem(penalty, "ten")).toBe('must be a number, got "ten"');
    expect(problem(penalty, "-1")).toBe("must be >= 0, got -1");
    expect(buildConfig([penalty], { "params.disc_grad_penalty": "10" }, {})).toEqual({ params: { disc_grad_penalty: 10 } });
    expect(buildConfig([penalty], { "params.disc_grad_penalty": "" }, {})).toEqual({});
  });

  it("collects problems by field, skipping the picked ones", () => {
    const fields = [f({ name: "seed" }), f({ name: "eval_every", minimum: 1 })];
    expect(problems(fields, { seed: "x", eval_every: "0" })).toEqual({ eval_every: "must be >= 1, got 0" });
  });
});

describe("buildConfig", () => {
  const fields = [
    f({ name: "total_timesteps", default: 1000000 }),
    f({ name: "label_file", type: "str | None", nullable: true, default: null }),
    f({ name: "ppo.n_steps", group: "ppo", default: 2048 }),
    f({ name: "ppo.gamma", group: "ppo", type: "float", default: 0.99 }),
    f({ name: "params.disc_lr", group: "params", type: "float", default: 0.0003 }),
    f({ name: "params.window", group: "params", default: 100 }),
  ];
  const envPpo = { n_steps: 256, gamma: 0.9 };

  it("leaves ppo out at the env's defaults and params at theirs", () => {
    const values = initialValues(fields, envPpo);
    expect(values["ppo.n_steps"]).toBe("256");
    expect(buildConfig(fields, values, envPpo)).toEqual({ total_timesteps: 1000000 });
  });

  it("sends ppo whole when one value changes, and only the changed params", () => {
    const values = { ...initialValues(fields, envPpo), "ppo.n_steps": "64", "params.window": "10", total_timesteps: "512" };
    expect(buildConfig(fields, values, envPpo)).toEqual({
      total_timesteps: 512,
      ppo: { n_steps: 64, gamma: 0.9 },
      params: { window: 10 },
    });
  });

  it("starts a clone from the source run's config", () => {
    const values = initialValues(fields, envPpo, { total_timesteps: 5000, params: { window: 7 }, ppo: { n_steps: 32 } });
    expect(values).toMatchObject({ total_timesteps: "5000", "params.window": "7", "ppo.n_steps": "32", "ppo.gamma": "0.9" });
  });
});

describe("parseSeeds", () => {
  it("reads lists and ranges", () => {
    expect(parseSeeds("0")).toEqual([0]);
    expect(parseSeeds("0, 2, 2")).toEqual([0, 2]);
    expect(parseSeeds("1-3, 7")).toEqual([1, 2, 3, 7]);
  });

  it("explains what is wrong", () => {
    expect(() => parseSeeds("a")).toThrow('"a" is not a seed');
    expect(() => parseSeeds("3-1")).toThrow("runs backwards");
    expect(() => parseSeeds(" ")).toThrow("at least one seed");
  });
});

describe("parseSweptFields", () => {
  it("reads one dotted field a line with typed values", () => {
    const { fields, problem } = parseSweptFields("params.disc_lr = 1e-4, 3e-4\n\nppo.use_sde=true,false\nlabel_fraction = 0.1\n");
    expect(problem).toBeNull();
    expect(fields).toEqual({
      "params.disc_lr": [1e-4, 3e-4],
      "ppo.use_sde": [true, false],
      label_fraction: [0.1],
    });
  });
  it("keeps text values and names the line at fault", () => {
    expect(parseSweptFields("params.promise_target = fixed_disc, likelihood_gain").fields).toEqual({
      "params.promise_target": ["fixed_disc", "likelihood_gain"],
    });
    expect(parseSweptFields("params.disc_lr 1e-4").problem).toMatch(/line 1/);
    expect(parseSweptFields("a = 1\nBad.Field = 2").problem).toMatch(/line 2/);
    expect(parseSweptFields("a = 1\na = 2").problem).toMatch(/given twice/);
  });
});

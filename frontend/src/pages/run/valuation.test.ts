// @vitest-environment node
import { describe, expect, it } from "vitest";
import { valuation } from "./valuation";

describe("valuation histograms", () => {
  it("prefers the demonstrations' scores and drops non-finite values", () => {
    const recording = { confidence: [0.2, 0.3], demo_confidence: [0.9, null, 0.1] };
    expect(valuation(recording, "confidence")).toEqual({
      key: "confidence",
      values: [0.9, 0.1],
      over: "demonstrations",
    });
  });

  it("falls back to the episode's steps, and is empty without either", () => {
    expect(valuation({ promise: [0.5] }, "promise").over).toBe("policy steps");
    expect(valuation({ promise: [0.5] }, "promise").values).toEqual([0.5]);
    expect(valuation(undefined, "confidence").values).toEqual([]);
  });
});

// @vitest-environment node
import { describe, expect, it } from "vitest";
import { phaseOf, phaseShifts } from "./phases";

describe("phases of the scheduler", () => {
  it("classifies rho against the dead band", () => {
    expect(phaseOf(0.01, 0.005)).toBe("rising");
    expect(phaseOf(-0.01, 0.005)).toBe("falling");
    expect(phaseOf(0.005, 0.005)).toBe("steady");
  });

  it("marks each change of phase at its step", () => {
    const shifts = phaseShifts([0, 1, 2, 3, 4, 5], [0, 0, 0.02, 0.03, -0.02, NaN], 0.005);
    expect(shifts).toEqual([
      { step: 2, from: "steady", to: "rising" },
      { step: 4, from: "rising", to: "falling" },
    ]);
  });
});

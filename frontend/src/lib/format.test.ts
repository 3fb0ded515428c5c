// @vitest-environment node
import { describe, expect, it } from "vitest";
import { formatDuration, formatNumber, runSeconds } from "./format";

describe("formats", () => {
  it("formats durations", () => {
    expect(formatDuration(12.4)).toBe("12s");
    expect(formatDuration(187)).toBe("3m 07s");
    expect(formatDuration(3720)).toBe("1h 02m");
    expect(formatDuration(null)).toBe("—");
  });

  it("formats numbers", () => {
    expect(formatNumber(-152.345)).toBe("-152.3");
    expect(formatNumber(0.12345)).toBe("0.12");
    expect(formatNumber(null)).toBe("—");
    expect(formatNumber(2e7)).toBe("2.00e+7");
  });

  it("measures a run from start to finish, or to now", () => {
    const run = { started_at: "2026-01-01T00:00:00Z", finished_at: "2026-01-01T00:01:30Z" };
    expect(runSeconds(run)).toBe(90);
    expect(runSeconds({ started_at: "2026-01-01T00:00:00Z" }, Date.parse("2026-01-01T00:00:10Z"))).toBe(10);
    expect(runSeconds({})).toBeNull();
  });
});

import { describe, expect, it } from "vitest";
import { decimalsFor, formatLogTick, formatTick, tickValues, widest } from "./axes";

describe("tick labels", () => {
  it("keep the sign and the thousands of negative returns", () => {
    expect([-1600, -1400, -1200, -1000].map((v) => formatTick(v, 200))).toEqual(["-1,600", "-1,400", "-1,200", "-1,000"]);
    expect(formatTick(-500, 100)).toBe("-500");
  });
  it("shorten big values with a suffix, with enough decimals to differ", () => {
    expect(formatTick(1_000_000, 200_000)).toBe("1.0M");
    expect(formatTick(1_200_000, 200_000)).toBe("1.2M");
    expect(formatTick(250_000, 50_000)).toBe("250,000");
    expect(formatTick(-3_500_000, 500_000)).toBe("-3.5M");
    expect(formatTick(2e9, 1e9)).toBe("2G");
  });
  it("give small steps their decimals", () => {
    expect(decimalsFor(0.005)).toBe(3);
    expect(decimalsFor(0.025)).toBe(3);
    expect(formatTick(0.025, 0.025)).toBe("0.025");
    expect(formatTick(-0.05, 0.025)).toBe("-0.050");
    expect(decimalsFor(2.5)).toBe(1);
    expect(formatTick(0.005, 0.005)).toBe("0.005");
    expect(formatTick(0.1, 0.1)).toBe("0.1");
    expect(formatTick(1e-8, 1e-8)).toBe("1.0e-8");
    expect(formatTick(2e-17, 0.2)).toBe("0.0");
  });
  it("label log ticks one by one", () => {
    expect(formatLogTick(1000)).toBe("1,000");
    expect(formatLogTick(0.01)).toBe("0.01");
    expect(formatLogTick(-100)).toBe("-100");
    expect(formatLogTick(1e-6)).toBe("1e-6");
  });
  it("build uPlot's values callback", () => {
    const values = tickValues()(null as never, [-1600, -800, 0], 1, 50, 800);
    expect(values).toEqual(["-1,600", "-800", "0"]);
  });
  it("measure the widest label", () => {
    expect(widest(["-1,600", "0", null], (t) => t.length * 7)).toBe(42);
  });
});

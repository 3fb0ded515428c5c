import { describe, expect, it } from "vitest";
import { barWidths, kappaColor, pct, strength } from "./figures";

describe("agreement figures", () => {
  it("names kappa ranges after Landis and Koch", () => {
    expect(strength(null)).toBe("undefined");
    expect(strength(-0.1)).toBe("poor");
    expect(strength(0.15)).toBe("slight");
    expect(strength(0.5)).toBe("moderate");
    expect(strength(0.7)).toBe("substantial");
    expect(strength(0.95)).toBe("almost perfect");
  });
  it("colours negative kappas red and positive ones green", () => {
    expect(kappaColor(-1)).toBe("rgba(196, 50, 28, 0.60)");
    expect(kappaColor(1)).toBe("rgba(29, 138, 74, 0.60)");
    expect(kappaColor(undefined)).toBe("transparent");
  });
  it("clips bar widths to the plot", () => {
    expect(barWidths([0, 0.5, 1.2, null], 200)).toEqual([0, 100, 200, 0]);
    expect(pct(0.8234)).toBe("82.3 %");
    expect(pct(null)).toBe("–");
  });
});

import { describe, expect, it } from "vitest";
import { totalsText } from "./practiceText";

describe("practice totals", () => {
  it("count every episode and say which are not counted", () => {
    expect(totalsText(3, 0)).toBe("3 episodes, 0 finished (3 stopped early are not counted)");
    expect(totalsText(2, 1)).toBe("2 episodes, 1 finished (1 stopped early is not counted)");
    expect(totalsText(1, 1)).toBe("1 episode, 1 finished");
  });
});

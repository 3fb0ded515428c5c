// @vitest-environment node
import { describe, expect, it } from "vitest";
import { tokenState } from "./AccountPage";

const token = (over: Record<string, unknown> = {}) =>
  ({
    id: 1,
    name: "ci",
    prefix: "pcail_abc",
    created_at: "2026-01-01T00:00:00Z",
    expires_at: "2026-02-01T00:00:00Z",
    revoked_at: null,
    ...over,
  }) as never;

describe("tokenState", () => {
  it("says active, expired or revoked", () => {
    const now = new Date("2026-01-15T00:00:00Z");
    expect(tokenState(token(), now)).toBe("active");
    expect(tokenState(token(), new Date("2026-03-01T00:00:00Z"))).toBe("expired");
    expect(tokenState(token({ revoked_at: "2026-01-10T00:00:00Z" }), now)).toBe("revoked");
  });
});

// @vitest-environment node
import { describe, expect, it } from "vitest";
import { ApiError, toApiError } from "./client";

describe("toApiError", () => {
  it("keeps the service's message and the field it names", () => {
    const err = toApiError(422, { detail: "seed: must be >= 0", field: "seed" });
    expect(err).toBeInstanceOf(ApiError);
    expect(err.status).toBe(422);
    expect(err.message).toBe("seed: must be >= 0");
    expect(err.fields).toEqual({ seed: "seed: must be >= 0" });
  });

  it("turns FastAPI's validation list into messages per field", () => {
    const err = toApiError(422, {
      detail: [
        { loc: ["body", "config"], msg: "Field required" },
        { loc: ["query", "limit"], msg: "Input should be less than or equal to 500" },
      ],
    });
    expect(err.fields).toEqual({
      config: "Field required",
      limit: "Input should be less than or equal to 500",
    });
    expect(err.message).toBe(
      "config: Field required; limit: Input should be less than or equal to 500",
    );
  });

  it("says which status came back when the body has no detail", () => {
    expect(toApiError(502, null).message).toBe(
      "The service failed on this request (502); try again, or ask an admin to look at its log.",
    );
    expect(toApiError(418, null).message).toBe("The service refused this request (418).");
  });
});

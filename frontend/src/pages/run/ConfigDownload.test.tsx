import { fireEvent, render, screen, waitFor } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";
import type { RunPublic } from "../../api/client";
import { ConfigDownload } from "./ConfigDownload";

// The client keeps the fetch it was made with: stub it before the modules load.
const fetchMock = vi.hoisted(() => {
  const mock = vi.fn();
  globalThis.fetch = mock as unknown as typeof fetch;
  return mock;
});

const RUN = { id: 7 } as RunPublic;

afterEach(() => {
  fetchMock.mockReset();
  vi.restoreAllMocks();
});

describe("ConfigDownload", () => {
  it("saves the run's config in the chosen format under the service's file name", async () => {
    fetchMock.mockResolvedValue(
      new Response("algo = \"gail\"\n", {
        headers: { "content-type": "application/toml", "content-disposition": 'attachment; filename="run-7-config.toml"' },
      }),
    );
    URL.createObjectURL = vi.fn(() => "blob:config");
    URL.revokeObjectURL = vi.fn();
    const saved: string[] = [];
    vi.spyOn(HTMLAnchorElement.prototype, "click").mockImplementation(function (this: HTMLAnchorElement) {
      saved.push(`${this.download} ${this.href}`);
    });
    render(<ConfigDownload run={RUN} />);
    fireEvent.click(screen.getByRole("button", { name: "Download as TOML" }));
    await waitFor(() => expect(saved).toEqual(["run-7-config.toml blob:config"]));
    const request = fetchMock.mock.calls[0][0] as Request;
    expect(new URL(request.url).pathname).toBe("/api/v1/runs/7/files/config.toml");
    expect(screen.getByRole("button", { name: "Download as YAML" })).toBeInTheDocument();
    expect(screen.getByText(/pcail train --config run-7-config.yaml/)).toBeInTheDocument();
  });

  it("says why when the service refuses", async () => {
    fetchMock.mockResolvedValue(
      new Response(JSON.stringify({ detail: "There is no run 7." }), {
        status: 404,
        headers: { "content-type": "application/json" },
      }),
    );
    render(<ConfigDownload run={RUN} />);
    fireEvent.click(screen.getByRole("button", { name: "Download as YAML" }));
    expect(await screen.findByRole("alert")).toHaveTextContent("There is no run 7.");
  });
});

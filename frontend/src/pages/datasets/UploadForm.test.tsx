import { QueryClient, QueryClientProvider } from "@tanstack/react-query";
import { fireEvent, render, screen, waitFor } from "@testing-library/react";
import { readFileSync } from "node:fs";
import { afterEach, describe, expect, it, vi } from "vitest";
import { EXAMPLE, UploadForm } from "./UploadForm";

const fetchMock = vi.hoisted(() => {
  const mock = vi.fn();
  globalThis.fetch = mock as unknown as typeof fetch;
  return mock;
});
afterEach(() => fetchMock.mockReset());

function renderForm() {
  const client = new QueryClient({ defaultOptions: { queries: { staleTime: Infinity, retry: false } } });
  client.setQueryData(["envs"], [{ env_id: "Pendulum-v1" }, { env_id: "Hopper-v5" }]);
  render(
    <QueryClientProvider client={client}>
      <UploadForm onUploaded={() => {}} />
    </QueryClientProvider>,
  );
}

describe("UploadForm", () => {
  it("says which files and arrays it takes, with docs/datasets.md's example", () => {
    renderForm();
    const text = screen.getByTestId("upload-formats").textContent ?? "";
    for (const part of [".npz", ".h5", "obs", "acts", "episode_starts", "next_obs", "terminated/truncated", "confidence", "meta"]) {
      expect(text).toContain(part);
    }
    expect(readFileSync("../docs/datasets.md", "utf8")).toContain(EXAMPLE);
  });

  it("chooses the task from the service's list and sends it", async () => {
    fetchMock.mockResolvedValue(new Response(JSON.stringify({ id: 9, name: "mine" }), { status: 201 }));
    renderForm();
    const task = screen.getByLabelText("Task (when the file has none)");
    expect(task.tagName).toBe("SELECT");
    expect([...(task as HTMLSelectElement).options].map((o) => o.value)).toEqual(["", "Pendulum-v1", "Hopper-v5"]);
    fireEvent.change(screen.getByLabelText("Dataset file"), { target: { files: [new File(["x"], "mine.npz")] } });
    fireEvent.change(task, { target: { value: "Pendulum-v1" } });
    fireEvent.click(screen.getByRole("button", { name: "Upload" }));
    await waitFor(() => expect(fetchMock).toHaveBeenCalled());
    const body = fetchMock.mock.calls[0][1].body as FormData;
    expect(body.get("env_id")).toBe("Pendulum-v1");
    expect(body.get("name")).toBe("mine");
  });
});

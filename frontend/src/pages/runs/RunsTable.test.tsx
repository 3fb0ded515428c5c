import { fireEvent, render, screen, within } from "@testing-library/react";
import { MemoryRouter } from "react-router-dom";
import { describe, expect, it, vi } from "vitest";
import type { RunSummary } from "../../api/client";
import { RunsTable, actionsFor } from "./RunsTable";

function run(over: Partial<RunSummary>): RunSummary {
  return {
    id: 1, name: "", algo: "pcail", env_id: "Pendulum-v1", status: "running", seed: 3, tags: ["smoke"],
    dataset_id: 1, label_set_id: null, sweep_id: null, parent_id: null, created_by_id: 1,
    created_at: "2026-01-01T00:00:00Z", queued_at: null, started_at: "2026-01-01T00:00:00Z",
    finished_at: "2026-01-01T00:02:05Z", heartbeat_at: null, worker: null, attempt: 1,
    cancel_requested: false, progress_done: 256, progress_total: 512, error: null,
    score: -150.25, iterations: null, timesteps: null,
    ...over,
  } as RunSummary;
}

const noop = () => {};

describe("RunsTable", () => {
  it("shows each run's columns", () => {
    render(
      <MemoryRouter>
        <RunsTable runs={[run({})]} selected={new Set()} onToggle={noop} sort={{ key: "id", order: "desc" }} onSort={noop} canManage onAction={noop} />
      </MemoryRouter>,
    );
    const row = screen.getAllByRole("row")[1];
    const cells = within(row).getAllByRole("cell").map((c) => c.textContent);
    expect(cells.slice(1, 11)).toEqual(["1", "—", "running", "pcail", "Pendulum-v1", "3", "smoke", "-150.3", " 50% · 2/s · 2m 05s left", "2m 05s"]);
    expect(screen.getByRole("progressbar", { name: "Progress of run 1" })).toHaveAttribute("value", "256");
  });

  it("offers actions by state, none to a labeler", () => {
    expect(actionsFor({ status: "running" })).toEqual(["cancel", "clone"]);
    expect(actionsFor({ status: "failed" })).toEqual(["clone", "delete"]);
    expect(actionsFor({ status: "errored" })).toEqual(["retry", "clone", "delete"]);
    expect(actionsFor({ status: "lost" })).toEqual(["retry", "clone", "delete"]);
    expect(actionsFor({ status: "succeeded" })).toEqual(["clone", "delete"]);
    render(
      <MemoryRouter>
        <RunsTable runs={[run({})]} selected={new Set()} onToggle={noop} sort={{ key: "id", order: "desc" }} onSort={noop} canManage={false} onAction={noop} />
      </MemoryRouter>,
    );
    expect(screen.queryByRole("button", { name: /cancel/i })).toBeNull();
    expect(screen.queryByRole("columnheader", { name: "Actions" })).toBeNull();
  });

  it("sorts by a header (descending first, then ascending) and marks it", () => {
    const onSort = vi.fn();
    const { rerender } = render(
      <MemoryRouter>
        <RunsTable runs={[]} selected={new Set()} onToggle={noop} sort={{ key: "id", order: "desc" }} onSort={onSort} canManage onAction={noop} />
      </MemoryRouter>,
    );
    fireEvent.click(screen.getByRole("button", { name: "Sort by score" }));
    expect(onSort).toHaveBeenLastCalledWith({ key: "score", order: "desc" });
    rerender(
      <MemoryRouter>
        <RunsTable runs={[]} selected={new Set()} onToggle={noop} sort={{ key: "score", order: "desc" }} onSort={onSort} canManage onAction={noop} />
      </MemoryRouter>,
    );
    expect(screen.getByRole("columnheader", { name: /Score/ })).toHaveAttribute("aria-sort", "descending");
    fireEvent.click(screen.getByRole("button", { name: "Sort by score" }));
    expect(onSort).toHaveBeenLastCalledWith({ key: "score", order: "asc" });
  });

  it("asks before deleting and reports selection", () => {
    const onAction = vi.fn();
    const onToggle = vi.fn();
    render(
      <MemoryRouter>
        <RunsTable runs={[run({ id: 7, status: "succeeded" })]} selected={new Set()} onToggle={onToggle} sort={{ key: "id", order: "desc" }} onSort={noop} canManage onAction={onAction} />
      </MemoryRouter>,
    );
    fireEvent.click(screen.getByRole("button", { name: "Delete run 7" }));
    expect(onAction).not.toHaveBeenCalled();
    fireEvent.click(screen.getByRole("button", { name: "Confirm delete run 7" }));
    expect(onAction).toHaveBeenCalledWith("delete", expect.objectContaining({ id: 7 }));
    fireEvent.click(screen.getByRole("checkbox", { name: "Select run 7" }));
    expect(onToggle).toHaveBeenCalledWith(7);
  });
});

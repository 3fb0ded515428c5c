import { render, screen, within } from "@testing-library/react";
import userEvent from "@testing-library/user-event";
import { describe, expect, it, vi } from "vitest";
import type { Segment } from "./api";
import { Progress } from "./Progress";
import { SegmentList } from "./SegmentList";

const segment = (id: number, t0: number, t1: number, label: number, author: string): Segment => ({
  id,
  label_set_id: 1,
  trajectory: 0,
  t0,
  t1,
  label,
  author,
  replaces_id: null,
  created_by_id: 1,
  created_at: "2026-12-16T12:00:00Z",
  superseded_at: null,
});

const segments = [segment(4, 10, 60, 1, "ann@x.org"), segment(7, 80, 100, 0, "bob@x.org")];

function renderList() {
  const handlers = { onSelect: vi.fn(), onEdit: vi.fn(), onDelete: vi.fn() };
  render(
    <SegmentList
      segments={segments}
      selectedId={7}
      length={200}
      canChange={(s) => s.author === "ann@x.org"}
      {...handlers}
    />,
  );
  return handlers;
}

describe("SegmentList", () => {
  it("shows each segment's range, label and author; only one's own may change", () => {
    renderList();
    const rows = within(screen.getByRole("table", { name: "Segments" })).getAllByRole("row");
    expect(rows.slice(1).map((r) => r.textContent)).toEqual([
      expect.stringContaining("[10, 60)50optimalann@x.org"),
      expect.stringContaining("[80, 100)20sub-optimalbob@x.org"),
    ]);
    expect(rows[2]).toHaveAttribute("aria-selected", "true");
    expect(screen.getByRole("button", { name: "Edit segment [10, 60)" })).toBeEnabled();
    expect(screen.getByRole("button", { name: "Delete segment [80, 100)" })).toBeDisabled();
  });

  it("edits a range and label, refusing an invalid one", async () => {
    const user = userEvent.setup();
    const { onEdit, onDelete, onSelect } = renderList();
    await user.click(screen.getByRole("button", { name: "Select segment [10, 60)" }));
    expect(onSelect).toHaveBeenCalledWith(4);
    await user.click(screen.getByRole("button", { name: "Edit segment [10, 60)" }));
    const form = screen.getByRole("form", { name: "Edit segment [10, 60)" });
    const to = within(form).getByLabelText("To step (exclusive)");
    await user.clear(to);
    await user.type(to, "250");
    expect(within(form).getByRole("alert")).toHaveTextContent("need 0 ≤ from < to ≤ 200");
    expect(within(form).getByRole("button", { name: "Save" })).toBeDisabled();
    await user.clear(to);
    await user.type(to, "70");
    await user.selectOptions(within(form).getByLabelText("Label"), "sub-optimal");
    await user.click(within(form).getByRole("button", { name: "Save" }));
    expect(onEdit).toHaveBeenCalledWith(4, { t0: 10, t1: 70, label: 0 });
    await user.click(screen.getByRole("button", { name: "Delete segment [10, 60)" }));
    expect(onDelete).toHaveBeenCalledWith(4);
  });
});

describe("Progress", () => {
  it("shows coverage toward the target, per labeler, and offers the suggestion", async () => {
    const onPick = vi.fn();
    render(
      <Progress
        coverage={{
          labeled: 70,
          total: 1000,
          fraction: 0.07,
          target_fraction: 0.2,
          reached: false,
          optimal: 50,
          suboptimal: 20,
          labelers: [
            { author: "ann@x.org", segments: 1, labeled: 50 },
            { author: "bob@x.org", segments: 1, labeled: 20 },
          ],
        }}
        suggestion={{
          trajectory: 3,
          rule: "r",
          ranking: [{ trajectory: 3, length: 200, labeled: 0, uncertainty: 0.97, estimate: 0.5 }],
        }}
        current={0}
        onPick={onPick}
      />,
    );
    expect(screen.getByText(/Labeled 7.0% of 20.0% target/)).toBeInTheDocument();
    expect(screen.getByRole("progressbar", { name: "Progress toward the target labeled fraction" })).toHaveAttribute(
      "value",
      "0.07",
    );
    expect(screen.getByLabelText("Coverage")).toHaveTextContent("70 of 1000 steps labeled (50 optimal, 20 sub-optimal)");
    expect(within(screen.getByRole("list", { name: "Labelers" })).getAllByRole("listitem")[1]).toHaveTextContent(
      "bob@x.org: 20 steps in 1 segment",
    );
    expect(screen.getByText(/trajectory 3/)).toBeInTheDocument();
    await userEvent.click(screen.getByRole("button", { name: "Label suggested trajectory" }));
    expect(onPick).toHaveBeenCalledWith(3);
  });
});

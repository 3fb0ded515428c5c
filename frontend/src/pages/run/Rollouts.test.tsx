import { fireEvent, render, screen, within } from "@testing-library/react";
import { describe, expect, it } from "vitest";
import type { Schemas } from "../../api/client";
import { Rollouts, ROLLOUTS_PER_PAGE } from "./Rollouts";

const rollouts = Array.from(
  { length: 45 },
  (_, i) => ({ id: i + 1, run_id: 1, step: i, episode: 0, ret: -100 + i, length: 200, info: { iteration: i } }) as unknown as Schemas["RolloutPublic"],
);

describe("Rollouts", () => {
  it("pages the episodes, newest first", () => {
    render(<Rollouts runId={1} rollouts={rollouts} shown={null} onShow={() => {}} live={false} />);
    const table = screen.getByRole("table", { name: "Rollouts" });
    const ids = () => within(table).getAllByRole("row").slice(1).map((r) => Number(r.getAttribute("data-rollout-id")));
    expect(ids()).toHaveLength(ROLLOUTS_PER_PAGE);
    expect(ids()[0]).toBe(45);
    const pager = screen.getByRole("navigation", { name: "Rollout pages" });
    expect(pager).toHaveTextContent("Page 1 of 3 · 45 episodes");
    expect(within(pager).getByRole("button", { name: "Newer episodes" })).toBeDisabled();
    fireEvent.click(within(pager).getByRole("button", { name: "Older episodes" }));
    fireEvent.click(within(pager).getByRole("button", { name: "Older episodes" }));
    expect(ids()).toEqual([5, 4, 3, 2, 1]);
    expect(within(pager).getByRole("button", { name: "Older episodes" })).toBeDisabled();
  });

  it("shows no pager for one page", () => {
    render(<Rollouts runId={1} rollouts={rollouts.slice(0, 3)} shown={null} onShow={() => {}} live={false} />);
    expect(screen.queryByRole("navigation", { name: "Rollout pages" })).toBeNull();
  });
});

import { render, screen, within } from "@testing-library/react";
import { describe, expect, it } from "vitest";
import { scoreTable } from "../../lib/stats";
import { ScoreTableView } from "./ScoreTableView";

describe("ScoreTableView", () => {
  it("lays out methods x tasks as mean ± std and bolds the best per task", () => {
    const table = scoreTable([
      { algo: "pcail", env_id: "Hopper-v5", score: 3000 },
      { algo: "pcail", env_id: "Hopper-v5", score: 3200 },
      { algo: "gail", env_id: "Hopper-v5", score: 1000 },
      { algo: "gail", env_id: "Pendulum-v1", score: -200 },
    ]);
    render(<ScoreTableView table={table} />);
    const rows = screen.getAllByRole("row");
    expect(within(rows[0]).getAllByRole("columnheader").map((c) => c.textContent)).toEqual(["Method", "Hopper-v5", "Pendulum-v1"]);
    expect(within(rows[1]).getAllByRole("cell").map((c) => c.textContent)).toEqual(["3100.0 ± 100.0 (2)", "—"]);
    expect(within(rows[1]).getByText("3100.0 ± 100.0").tagName).toBe("STRONG");
    expect(within(rows[2]).getAllByRole("cell").map((c) => c.textContent)).toEqual(["1000.0 (1)", "-200.0 (1)"]);
  });
});

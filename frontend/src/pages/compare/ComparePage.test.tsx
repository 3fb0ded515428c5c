import { QueryClient, QueryClientProvider } from "@tanstack/react-query";
import { render, screen, within } from "@testing-library/react";
import { MemoryRouter } from "react-router-dom";
import { describe, expect, it, vi } from "vitest";
import type { RunPublic, Schemas } from "../../api/client";
import { ComparePage } from "./ComparePage";

// jsdom has no matchMedia, which uPlot reads when it loads.
vi.hoisted(() => {
  window.matchMedia ??= ((media: string) => ({ matches: false, media, addEventListener() {}, removeEventListener() {} })) as never;
});

const field = (name: string, value: unknown = null) => ({ name, default: value }) as Schemas["ConfigField"];
const METHODS = [
  { name: "pcail", reads_labels: true, needs_next_obs: false, fields: [field("total_timesteps", 1000000), field("label_fraction", 0.2), field("params.window")] },
  { name: "gail", reads_labels: false, needs_next_obs: false, fields: [field("total_timesteps", 1000000), field("label_fraction", 0.2), field("params.disc_lr")] },
];
const run = (id: number, algo: string, config: Record<string, unknown>, score: number) =>
  ({
    id, algo, env_id: "Pendulum-v1", status: "succeeded", tags: [], dataset_id: 1, label_set_id: null, score,
    config: { algo, env_id: "Pendulum-v1", dataset: "/srv/p.npz", seed: id, ...config },
  }) as unknown as RunPublic;

/** The page on a cache holding what the service would answer (no requests made). */
function renderPage(url: string, runs: RunPublic[], missing: { id: number; why: string }[] = []) {
  const client = new QueryClient({ defaultOptions: { queries: { staleTime: Infinity, retry: false } } });
  const ids = runs.map((r) => r.id).concat(missing.map((m) => m.id));
  client.setQueryData(["runs", "compare", ids], { data: runs, missing });
  client.setQueryData(["algorithms"], METHODS);
  client.setQueryData(["datasets", "all"], { data: [{ id: 1, name: "suite/pendulum-pngail" }], count: 1 });
  for (const id of ids) {
    client.setQueryData(["metric-keys", id], []);
    client.setQueryData(["metrics", id, ["eval/return_mean", "time/timesteps"]], { series: [] });
  }
  return render(
    <QueryClientProvider client={client}>
      <MemoryRouter initialEntries={[url]}>
        <ComparePage />
      </MemoryRouter>
    </QueryClientProvider>,
  );
}

describe("ComparePage", () => {
  it("pools no runs of different budgets and says which it kept apart", () => {
    const runs = [
      run(1, "pcail", { total_timesteps: 8192, params: { window: 5 } }, -900),
      run(2, "pcail", { total_timesteps: 81920, params: { window: 9 } }, -200),
      run(3, "gail", { total_timesteps: 8192, params: { disc_lr: 0.001, window: 7 } }, -1000),
    ];
    renderPage("/compare?ids=1,2,3", runs);
    const notices = screen.getByRole("list", { name: "Runs kept apart" });
    expect(within(notices).getAllByRole("listitem").map((li) => li.textContent)).toEqual([
      "On Pendulum-v1, pcail: run 2 (budget 81,920 steps) is not pooled with run 1 (budget 8,192 steps): the budget differs.",
      "On Pendulum-v1 the groups differ in budget (8,192 steps / 81,920 steps): their scores are not comparable as they stand.",
    ]);
    const table = screen.getByRole("table", { name: "Final scores" });
    const rows = within(table).getAllByRole("row").map((r) => r.textContent);
    expect(rows).toContain("pcail (budget 8,192 steps)-900.0 (1)");
    expect(rows).toContain("pcail (budget 81,920 steps)-200.0 (1)");
  });

  it("diffs only the fields each method reads", () => {
    const runs = [
      run(1, "gail", { total_timesteps: 8192, params: { disc_lr: 0.001, window: 5 } }, -900),
      run(2, "gail", { total_timesteps: 8192, params: { disc_lr: 0.003, window: 9 } }, -800),
      run(3, "pcail", { total_timesteps: 8192, params: { disc_lr: 0.001, window: 9 } }, -700),
    ];
    renderPage("/compare?ids=1,2,3", runs);
    const diff = screen.getByRole("table", { name: "Config differences" });
    const fields = within(diff).getAllByRole("rowheader").map((h) => h.textContent);
    expect(fields).toContain("params.disc_lr");
    expect(fields).not.toContain("params.window"); // only pcail reads it
    expect(within(diff).getAllByText("not read by pcail")).toHaveLength(1); // pcail's disc_lr
    expect(screen.queryByRole("list", { name: "Runs kept apart" })).toBeNull();
  });

  it("names a run's dataset by its registered name, not its file", () => {
    renderPage("/compare?ids=1", [run(1, "gail", {}, -900)]);
    const table = screen.getByRole("table", { name: "Compared runs" });
    expect(within(table).getByText("suite/pendulum-pngail")).toBeInTheDocument();
    expect(within(table).queryByText(/p\.npz/)).toBeNull();
  });

  it("reports ids that name no run and parts that are not ids", () => {
    renderPage("/compare?ids=1,abc,99", [run(1, "gail", {}, -900)], [{ id: 99, why: "no such run" }]);
    expect(screen.getByTestId("bad-ids")).toHaveTextContent('Not compared: "abc" is not a run id; run 99: no such run.');
  });
});

import { QueryClient, QueryClientProvider } from "@tanstack/react-query";
import { fireEvent, render, screen } from "@testing-library/react";
import { MemoryRouter } from "react-router-dom";
import { describe, expect, it } from "vitest";
import type { ConfigField } from "./form";
import { LaunchPage } from "./LaunchPage";

const field = (over: Partial<ConfigField>): ConfigField => ({
  name: "x", group: "config", type: "int", default: 1, doc: "", required: false, nullable: false,
  choices: null, minimum: null, maximum: null, exclusive_minimum: false, ...over,
});

const FIELDS = [
  field({ name: "algo", type: "str", required: true, default: null }),
  field({ name: "total_timesteps", default: 1000000, minimum: 1, doc: "Environment steps." }),
  field({ name: "device", type: "Literal", default: "auto", choices: ["auto", "cpu", "cuda"] }),
  field({ name: "ppo.n_steps", group: "ppo", default: 2048, minimum: 0, exclusive_minimum: true }),
  field({ name: "params.alpha0", group: "params", type: "float", default: 1, minimum: 0, maximum: 1 }),
];

/** The page on a cache holding what the service would answer (no requests made). */
function renderPage() {
  const client = new QueryClient({ defaultOptions: { queries: { staleTime: Infinity, retry: false } } });
  client.setQueryData(["algorithms"], [{ name: "pcail", fields: FIELDS }, { name: "gail", fields: FIELDS }]);
  client.setQueryData(["envs"], [
    {
      env_id: "Pendulum-v1", obs_dim: 3, act_dim: 1, max_episode_steps: 200, can_terminate: false,
      ppo_source: "tuned", ppo_defaults: { n_steps: 256 },
    },
  ]);
  client.setQueryData(["datasets", "all"], {
    count: 1,
    data: [{ id: 4, name: "bundled/pendulum_mixture", env_id: "Pendulum-v1", n_trajectories: 5, path: "/p.npz" }],
  });
  client.setQueryData(["label-sets", 4], []);
  return render(
    <QueryClientProvider client={client}>
      <MemoryRouter>
        <LaunchPage />
      </MemoryRouter>
    </QueryClientProvider>,
  );
}

describe("LaunchPage", () => {
  it("generates inputs from the config fields with their defaults shown", () => {
    renderPage();
    expect(screen.getByLabelText("total_timesteps")).toHaveValue("1000000");
    expect(screen.getByLabelText("ppo.n_steps")).toHaveValue("256"); // the env's PPO default
    expect(screen.getByLabelText("device")).toHaveValue("auto");
    expect(screen.getByText("Environment steps. (default 1000000)")).toBeInTheDocument();
    expect(screen.getByLabelText("Dataset")).toHaveValue("4");
    expect(screen.queryByLabelText("algo")).toBeNull(); // picked, not generated
  });

  it("says what the chosen task is", () => {
    renderPage();
    expect(screen.getByLabelText("About Pendulum-v1")).toHaveTextContent(
      "observation size 3, action size 1 · episodes of at most 200 steps · never terminates, only the limit ends an episode · tuned PPO defaults",
    );
  });

  it("explains an invalid value as it is typed and blocks the launch", () => {
    renderPage();
    const input = screen.getByLabelText("total_timesteps");
    fireEvent.change(input, { target: { value: "-5" } });
    expect(input).toHaveAttribute("aria-invalid", "true");
    expect(screen.getByRole("alert")).toHaveTextContent("total_timesteps: must be >= 1, got -5");
    fireEvent.change(screen.getByLabelText("Seeds"), { target: { value: "0, x" } });
    fireEvent.click(screen.getByRole("button", { name: "Launch" }));
    const alerts = screen.getAllByRole("alert").map((a) => a.textContent);
    expect(alerts).toContain('seeds: "x" is not a seed (whole numbers, e.g. 0, 1, 2 or 0-4)');
    expect(screen.queryByText(/The service refused/)).toBeNull();
  });

  it("offers a sweep over algorithms x environments x seeds", () => {
    renderPage();
    fireEvent.click(screen.getByLabelText(/Sweep/));
    fireEvent.click(screen.getByRole("checkbox", { name: "gail" }));
    fireEvent.change(screen.getByLabelText("Seeds"), { target: { value: "0-2" } });
    expect(screen.getByText("6 runs")).toBeInTheDocument();
    expect(screen.getByRole("button", { name: "Launch sweep" })).toBeEnabled();
    expect(screen.getByLabelText("Dataset for Pendulum-v1")).toHaveValue("4");
    fireEvent.change(screen.getByLabelText("Swept fields"), {
      target: { value: "params.disc_lr = 1e-4, 3e-4\nppo.n_epochs = 5, 10" },
    });
    expect(screen.getByText("24 runs")).toBeInTheDocument();
  });
});

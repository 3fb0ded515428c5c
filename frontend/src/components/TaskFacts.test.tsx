import { QueryClient, QueryClientProvider } from "@tanstack/react-query";
import { render, screen } from "@testing-library/react";
import { describe, expect, it } from "vitest";
import type { Schemas } from "../api/client";
import { TaskFacts, taskFacts } from "./TaskFacts";

const HOPPER: Schemas["EnvPublic"] = {
  env_id: "Hopper-v5",
  obs_dim: 11,
  act_dim: 3,
  max_episode_steps: 1000,
  can_terminate: true,
  ppo_source: "tuned",
  ppo_defaults: {},
};
const OWN: Schemas["EnvPublic"] = {
  env_id: "my_robots:Arm-v0",
  obs_dim: null,
  act_dim: null,
  max_episode_steps: null,
  can_terminate: null,
  ppo_source: "generic",
  ppo_defaults: {},
};

describe("TaskFacts", () => {
  it("says a task's widths, how its episodes end and where its PPO defaults come from", () => {
    expect(taskFacts(HOPPER)).toEqual([
      "observation size 11, action size 3",
      "episodes of at most 1000 steps",
      "can terminate early (a fall, a goal)",
      "tuned PPO defaults",
    ]);
    expect(taskFacts({ ...HOPPER, can_terminate: false })[2]).toBe("never terminates, only the limit ends an episode");
    expect(taskFacts(OWN)).toEqual([
      "no episode limit",
      "whether episodes end early is not known",
      "generic PPO defaults",
    ]);
  });

  it("reads the task from the service's task list", () => {
    const client = new QueryClient({ defaultOptions: { queries: { staleTime: Infinity, retry: false } } });
    client.setQueryData(["envs"], [HOPPER, OWN]);
    const shown = (envId: string) =>
      render(
        <QueryClientProvider client={client}>
          <TaskFacts envId={envId} />
        </QueryClientProvider>,
      );
    shown("Hopper-v5");
    expect(screen.getByLabelText("About Hopper-v5")).toHaveTextContent(
      "observation size 11, action size 3 · episodes of at most 1000 steps · can terminate early",
    );
    shown("Ant-v5"); // a run's task the service no longer allows
    expect(screen.getByLabelText("About Ant-v5")).toHaveTextContent("not among the tasks this service allows now");
  });
});

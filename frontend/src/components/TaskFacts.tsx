/** What a task is, from `GET /envs`: its widths, how its episodes end, its PPO defaults. */
import { useQuery } from "@tanstack/react-query";
import { api, unwrap, type Schemas } from "../api/client";

type Env = Schemas["EnvPublic"];

/** The facts of a task as short phrases, in reading order. */
export function taskFacts(env: Env): string[] {
  const facts: string[] = [];
  if (env.obs_dim !== null && env.act_dim !== null) {
    facts.push(`observation size ${env.obs_dim}, action size ${env.act_dim}`);
  }
  facts.push(env.max_episode_steps === null ? "no episode limit" : `episodes of at most ${env.max_episode_steps} steps`);
  facts.push(
    env.can_terminate === null
      ? "whether episodes end early is not known"
      : env.can_terminate
        ? "can terminate early (a fall, a goal)"
        : "never terminates, only the limit ends an episode",
  );
  facts.push(env.ppo_source === "tuned" ? "tuned PPO defaults" : "generic PPO defaults");
  return facts;
}

export function TaskFacts({ envId }: { envId: string }) {
  const envs = useQuery({ queryKey: ["envs"], queryFn: () => unwrap(api.GET("/api/v1/envs")), staleTime: Infinity });
  if (!envs.data) return null;
  const env = envs.data.find((e) => e.env_id === envId);
  return (
    <span className="muted" aria-label={`About ${envId}`} data-testid="task-facts">
      {env ? taskFacts(env).join(" · ") : "not among the tasks this service allows now"}
    </span>
  );
}

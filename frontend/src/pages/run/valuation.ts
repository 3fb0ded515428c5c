/** Which scores a valuation histogram shows, from a rollout recording. */

export interface Valuation {
  key: string;
  values: number[];
  /** What was scored: the demonstrations, or the episode's own steps. */
  over: "demonstrations" | "policy steps";
}

/** The demonstrations' scores (`demo_<key>`) when recorded, else the episode's own steps. */
export function valuation(recording: Record<string, unknown> | undefined, key: string): Valuation {
  const finite = (name: string) => ((recording?.[name] as number[] | undefined) ?? []).filter(Number.isFinite);
  const demos = finite(`demo_${key}`);
  if (demos.length) return { key, values: demos, over: "demonstrations" };
  return { key, values: finite(key), over: "policy steps" };
}

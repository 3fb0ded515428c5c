/** The code a run was made with (its `versions.json`), as rows for the run page. */

/** Keys of `versions.json` shown, in order, with their labels. */
const SHOWN: [key: string, label: string][] = [
  ["pcail", "pcail"],
  ["git_commit", "git commit"],
  ["python", "Python"],
  ["torch", "torch"],
  ["stable-baselines3", "stable-baselines3"],
  ["gymnasium", "gymnasium"],
  ["mujoco", "mujoco"],
  ["numpy", "numpy"],
];

/** `[label, value]` rows of the recorded versions; a commit with local changes is
 * marked "(modified)", a missing commit reads "none (an installed package)". */
export function versionRows(recorded: unknown): [string, string][] {
  if (typeof recorded !== "object" || recorded === null) return [];
  const v = recorded as Record<string, unknown>;
  return SHOWN.flatMap(([key, label]): [string, string][] => {
    const value = v[key];
    if (key === "git_commit") {
      if (typeof value !== "string") return [[label, "none (an installed package)"]];
      return [[label, v.git_dirty === true ? `${value} (modified)` : value]];
    }
    return typeof value === "string" && value ? [[label, value]] : [];
  });
}

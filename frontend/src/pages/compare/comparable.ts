/**
 * What Compare may pool: runs are averaged together only when they share the
 * settings that change a score (the task, the dataset, the budget and, for a
 * method that reads labels, its labels); a group whose runs differ in one is
 * split, and the page says which runs went apart and why. Also: the run ids
 * of the URL, with the ones that are not ids.
 */
import type { RunPublic, Schemas } from "../../api/client";
import { LABEL_FIELDS } from "../launch/form";

type Algorithm = Schemas["AlgorithmPublic"];

export type Setting = "dataset" | "budget" | "labels";
export const SETTINGS: Setting[] = ["dataset", "budget", "labels"];
/** A run's value of each setting, as shown. */
export type Settings = Record<Setting, string>;

function defaultOf(method: Algorithm | undefined, name: string): unknown {
  return method?.fields.find((f) => f.name === name)?.default;
}

/**
 * The settings of `run` that change its score (the task is its chart); its
 * dataset by its registered name (`datasetNames`, by id; names are unique),
 * else by file and id.
 */
export function scoreSettings(
  run: RunPublic,
  method: Algorithm | undefined,
  datasetNames: ReadonlyMap<number, string> = new Map(),
): Settings {
  const config = run.config as Record<string, unknown>;
  const budget = Number(config.total_timesteps ?? defaultOf(method, "total_timesteps"));
  const file = String(config.dataset ?? "(none)").split("/").pop();
  const named = run.dataset_id != null ? datasetNames.get(run.dataset_id) : undefined;
  const dataset = named ?? (run.dataset_id != null ? `${file} (#${run.dataset_id})` : String(file));
  let labels = "no labels";
  if (method?.reads_labels ?? true) {
    const fraction = Number(config.label_fraction ?? defaultOf(method, "label_fraction"));
    if (run.label_set_id != null) labels = `label set ${run.label_set_id}`;
    else labels = Number.isFinite(fraction) ? `${Math.round(fraction * 1000) / 10} % simulated` : "simulated (default fraction)";
  }
  return { dataset, budget: Number.isFinite(budget) ? `${budget.toLocaleString("en")} steps` : "(unset)", labels };
}

export type Pool = {
  /** The group's name, with the settings that set it apart when its group was split. */
  name: string;
  group: string;
  runs: RunPublic[];
  settings: Settings;
};
/** A group whose runs did not share the settings, and the pools it became. */
export type Split = { group: string; differ: Setting[]; pools: Pool[] };

function describe(settings: Settings, which: Setting[]): string {
  return which.map((s) => (s === "dataset" ? settings.dataset : s === "budget" ? `budget ${settings.budget}` : settings.labels)).join(", ");
}

/**
 * The pools of one task's runs: per group (`groupsOf`), one pool per
 * combination of the score settings (`settingsOf`) its runs have.
 */
export function poolRuns(
  runs: RunPublic[],
  groupsOf: (run: RunPublic) => string[],
  settingsOf: (run: RunPublic) => Settings,
): { pools: Pool[]; splits: Split[] } {
  const groups = new Map<string, RunPublic[]>();
  for (const run of runs) for (const g of groupsOf(run)) groups.set(g, [...(groups.get(g) ?? []), run]);
  const pools: Pool[] = [];
  const splits: Split[] = [];
  for (const [group, members] of groups) {
    const bySettings = new Map<string, { settings: Settings; runs: RunPublic[] }>();
    for (const run of members) {
      const settings = settingsOf(run);
      const key = JSON.stringify(SETTINGS.map((s) => settings[s]));
      const entry = bySettings.get(key) ?? { settings, runs: [] };
      entry.runs.push(run);
      bySettings.set(key, entry);
    }
    const entries = [...bySettings.values()];
    const differ = SETTINGS.filter((s) => new Set(entries.map((e) => e.settings[s])).size > 1);
    const own = entries.map((e) => ({
      group,
      name: differ.length ? `${group} (${describe(e.settings, differ)})` : group,
      runs: e.runs,
      settings: e.settings,
    }));
    pools.push(...own);
    if (differ.length) splits.push({ group, differ, pools: own });
  }
  return { pools, splits };
}

const runList = (runs: RunPublic[]) => `run${runs.length > 1 ? "s" : ""} ${runs.map((r) => r.id).join(", ")}`;

/** "gail: run 3 (budget 81,920 steps) is not pooled with runs 1, 2 (budget 8,192 steps): the budget differs." */
export function splitMessage(split: Split): string {
  const [first, ...rest] = [...split.pools].sort((a, b) => b.runs.length - a.runs.length);
  const apart = rest.map((p) => `${runList(p.runs)} (${describe(p.settings, split.differ)})`).join(" and ");
  const verb = rest.length === 1 && rest[0].runs.length === 1 ? "is" : "are";
  return `${split.group}: ${apart} ${verb} not pooled with ${runList(first.runs)} (${describe(first.settings, split.differ)}): the ${split.differ.join(" and ")} ${split.differ.length > 1 ? "differ" : "differs"}.`;
}

/**
 * A warning when the pools of one task were not run alike (dataset or
 * budget; labels differ between methods by design), or null.
 */
export function mismatchMessage(env: string, pools: Pool[]): string | null {
  const differ = (["dataset", "budget"] as const).filter((s) => new Set(pools.map((p) => p.settings[s])).size > 1);
  if (differ.length === 0) return null;
  const what = differ.map((s) => `${s} (${[...new Set(pools.map((p) => p.settings[s]))].join(" / ")})`).join(" and ");
  return `On ${env} the groups differ in ${what}: their scores are not comparable as they stand.`;
}

/**
 * Whether a method reads a flattened config field: every field of its launch
 * form (GET /algorithms lists only the params it reads), label fields only
 * for methods that read labels; fields no method lists count as read.
 */
export function readsField(algorithms: Algorithm[], algo: string): (key: string) => boolean {
  const known = new Set(algorithms.flatMap((a) => a.fields.map((f) => f.name)));
  const method = algorithms.find((a) => a.name === algo);
  if (!method) return () => true;
  const own = new Set(method.fields.map((f) => f.name));
  return (key) => {
    if (LABEL_FIELDS.has(key) || key === "label_file") return method.reads_labels;
    return !known.has(key) || own.has(key);
  };
}

/** The run ids of `text` ("1, 2,3"), and the parts that are not ids. */
export function parseIds(text: string): { ids: number[]; bad: string[] } {
  const parts = text.split(/[\s,]+/).filter(Boolean);
  const ids: number[] = [];
  const bad: string[] = [];
  for (const part of parts) {
    const n = Number(part);
    if (/^\d+$/.test(part) && Number.isSafeInteger(n) && n > 0) {
      if (!ids.includes(n)) ids.push(n);
    } else bad.push(part);
  }
  return { ids, bad };
}

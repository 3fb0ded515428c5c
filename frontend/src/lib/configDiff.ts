/** Side-by-side config diff of compared runs: the fields where they differ. */

export type Flat = Record<string, string>;

/** `{ppo: {n_steps: 64}}` → `{"ppo.n_steps": "64"}` (values as JSON text). */
export function flatten(value: unknown, prefix = "", out: Flat = {}): Flat {
  if (value !== null && typeof value === "object" && !Array.isArray(value)) {
    for (const [k, v] of Object.entries(value as Record<string, unknown>)) flatten(v, prefix ? `${prefix}.${k}` : k, out);
  } else if (prefix) {
    out[prefix] = value === undefined ? "" : JSON.stringify(value);
  }
  return out;
}

export type DiffRow = { key: string; values: (string | null)[] };

/** Rows of the keys whose values are not the same in every config (missing: null). */
export function configDiff(configs: unknown[], { all = false } = {}): DiffRow[] {
  const flats = configs.map((c) => flatten(c));
  const keys = [...new Set(flats.flatMap((f) => Object.keys(f)))].sort();
  const rows: DiffRow[] = [];
  for (const key of keys) {
    const values = flats.map((f) => (key in f ? f[key] : null));
    if (all || new Set(values).size > 1) rows.push({ key, values });
  }
  return rows;
}

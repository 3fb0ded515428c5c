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

/** A row: each config's value (missing: null) and whether its method reads the field. */
export type DiffRow = { key: string; values: (string | null)[]; read: boolean[] };

/**
 * Rows of the keys whose values are not the same in every config that reads
 * them (missing: null). `reads[i](key)` says whether config i's method reads
 * a field (all do when absent): a field only some methods read differs only
 * where two of those differ (PCAIL's `params.window` is no difference from
 * GAIL runs).
 */
export function configDiff(
  configs: unknown[],
  { all = false, reads = [] }: { all?: boolean; reads?: ((key: string) => boolean)[] } = {},
): DiffRow[] {
  const flats = configs.map((c) => flatten(c));
  const keys = [...new Set(flats.flatMap((f) => Object.keys(f)))].sort();
  const rows: DiffRow[] = [];
  for (const key of keys) {
    const values = flats.map((f) => (key in f ? f[key] : null));
    const read = flats.map((_, i) => reads[i]?.(key) ?? true);
    const readValues = values.filter((_, i) => read[i]);
    if (all ? read.some(Boolean) : new Set(readValues).size > 1) rows.push({ key, values, read });
  }
  return rows;
}

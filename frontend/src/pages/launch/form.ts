/**
 * The launch form's model: fields from the algorithm's config schema, values
 * as typed text, checks that mirror the server's, and the config they make.
 */
import type { Schemas } from "../../api/client";

export type ConfigField = Schemas["ConfigField"];
export type Values = Record<string, string>;

/** Fields the form sets with its own pickers (not generated inputs). */
export const PICKED = new Set(["algo", "env_id", "dataset", "label_file", "seed", "tags"]);

/** Fields only the methods that read labels use (hidden for the others). */
export const LABEL_FIELDS = new Set(["label_fraction", "label_threshold", "soft_labels", "stratified_labels"]);

export function kind(field: ConfigField): "int" | "float" | "bool" | "choice" | "text" {
  if (field.choices) return "choice";
  // A nullable number ("float | None") is a number that may be left empty.
  const type = field.type.replace(/ \| None$/, "");
  if (type === "int") return "int";
  if (type === "float") return "float";
  if (type === "bool") return "bool";
  return "text";
}

/** The text a field shows for a value (its default, or a cloned run's). */
export function toText(value: unknown): string {
  if (value === null || value === undefined) return "";
  if (typeof value === "boolean") return value ? "true" : "false";
  return String(value);
}

/** Why a field's text is not an acceptable value, or null when it is. */
export function problem(field: ConfigField, text: string): string | null {
  const t = text.trim();
  const k = kind(field);
  if (t === "") {
    if (field.nullable || k === "text") return null;
    return "a value is required";
  }
  if (k === "choice") {
    return field.choices!.includes(t) ? null : `choose one of ${field.choices!.join(", ")}`;
  }
  if (k === "bool") return t === "true" || t === "false" ? null : "true or false";
  if (k !== "int" && k !== "float") return null;
  const value = Number(t);
  if (!Number.isFinite(value)) return `must be a number, got "${t}"`;
  if (k === "int" && !Number.isInteger(value)) return `must be a whole number, got ${t}`;
  const low = field.minimum;
  const high = field.maximum;
  if (low !== null && low !== undefined) {
    if (field.exclusive_minimum && value <= low) return `must be > ${low}, got ${t}`;
    if (!field.exclusive_minimum && value < low) return `must be >= ${low}, got ${t}`;
  }
  if (high !== null && high !== undefined && value > high) return `must be <= ${high}, got ${t}`;
  return null;
}

/** Every problem of the generated fields, by field name. */
export function problems(fields: ConfigField[], values: Values): Record<string, string> {
  const out: Record<string, string> = {};
  for (const field of fields) {
    if (PICKED.has(field.name)) continue;
    const p = problem(field, values[field.name] ?? "");
    if (p) out[field.name] = p;
  }
  return out;
}

function parse(field: ConfigField, text: string): unknown {
  const t = text.trim();
  const k = kind(field);
  if (t === "") return null;
  if (k === "int" || k === "float") return Number(t);
  if (k === "bool") return t === "true";
  return t;
}

/**
 * The config of the generated fields: top-level values, `params` with the
 * values that differ from their defaults, and `ppo` whole (the server takes
 * the environment's PPO defaults only when `ppo` is left out) when any PPO
 * value differs from `ppoDefaults`.
 */
export function buildConfig(
  fields: ConfigField[],
  values: Values,
  ppoDefaults: Record<string, unknown>,
): Record<string, unknown> {
  const config: Record<string, unknown> = {};
  const params: Record<string, unknown> = {};
  const ppo: Record<string, unknown> = {};
  let ppoChanged = false;
  for (const field of fields) {
    if (PICKED.has(field.name)) continue;
    const value = parse(field, values[field.name] ?? "");
    const [group, name] = field.name.includes(".") ? field.name.split(".", 2) : ["config", field.name];
    if (group === "ppo") {
      ppo[name] = value;
      if (value !== (ppoDefaults[name] ?? field.default)) ppoChanged = true;
    } else if (group === "params") {
      if (value !== field.default) params[name] = value;
    } else if (value !== null || field.nullable) {
      config[name] = value;
    }
  }
  if (ppoChanged) config.ppo = ppo;
  if (Object.keys(params).length) config.params = params;
  return config;
}

/** The texts a form starts from: defaults, the env's PPO defaults, then a source run's config. */
export function initialValues(
  fields: ConfigField[],
  ppoDefaults: Record<string, unknown>,
  source?: Record<string, unknown>,
): Values {
  const out: Values = {};
  for (const field of fields) {
    const [group, name] = field.name.includes(".") ? field.name.split(".", 2) : ["config", field.name];
    let value: unknown = field.default;
    if (group === "ppo" && name in ppoDefaults) value = ppoDefaults[name];
    if (source) {
      const holder = group === "config" ? source : (source[group] as Record<string, unknown> | undefined);
      if (holder && name in holder) value = holder[name];
    }
    out[field.name] = toText(value);
  }
  return out;
}

/** Seeds from `0`, `0, 1, 2` or `0-4`; throws with the reason when malformed. */
export function parseSeeds(text: string): number[] {
  const seeds: number[] = [];
  for (const part of text.split(",").map((p) => p.trim()).filter(Boolean)) {
    const range = /^(\d+)\s*-\s*(\d+)$/.exec(part);
    if (range) {
      const [a, b] = [Number(range[1]), Number(range[2])];
      if (b < a) throw new Error(`seed range ${part} runs backwards`);
      if (b - a >= 50) throw new Error(`seed range ${part} has more than 50 seeds`);
      for (let s = a; s <= b; s++) seeds.push(s);
    } else if (/^\d+$/.test(part)) {
      seeds.push(Number(part));
    } else {
      throw new Error(`"${part}" is not a seed (whole numbers, e.g. 0, 1, 2 or 0-4)`);
    }
  }
  if (seeds.length === 0) throw new Error("at least one seed");
  const unique = [...new Set(seeds)];
  if (unique.length > 50) throw new Error("at most 50 seeds");
  return unique;
}

export type SweptFields = Record<string, (string | number | boolean | null)[]>;

/** A sweep's extra axes from text, one field a line: `params.disc_lr = 1e-4, 3e-4`
 * (a dotted config field, then comma-separated values; numbers, true/false and
 * null as JSON, anything else as text). Returns the fields or the first problem. */
export function parseSweptFields(text: string): { fields: SweptFields; problem: string | null } {
  const fields: SweptFields = {};
  for (const [i, raw] of text.split("\n").entries()) {
    const line = raw.trim();
    if (!line) continue;
    const eq = line.indexOf("=");
    const name = eq < 0 ? "" : line.slice(0, eq).trim();
    const values = eq < 0 ? [] : line.slice(eq + 1).split(",").map((v) => v.trim()).filter(Boolean);
    if (!/^[a-z][a-z0-9_]*(\.[a-z][a-z0-9_]*)?$/.test(name) || values.length === 0) {
      return { fields, problem: `line ${i + 1}: write a config field, =, and comma-separated values` };
    }
    if (name in fields) return { fields, problem: `line ${i + 1}: ${name} is given twice` };
    fields[name] = values.map((v) => {
      try {
        const parsed: unknown = JSON.parse(v);
        return typeof parsed === "object" && parsed !== null ? v : (parsed as number | boolean | null);
      } catch {
        return v;
      }
    });
  }
  return { fields, problem: null };
}

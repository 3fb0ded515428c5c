/**
 * The paper-core suite's cells (`GET /paper/cells`): what the Launch page
 * starts as "the paper's cell", and the stored result a run's page shows
 * beside a run launched from one (the run carries the tag `paper-cell:<cell>`).
 */
import { useQuery } from "@tanstack/react-query";
import { api, unwrap, type Schemas } from "../api/client";
import { formatNumber } from "./format";

export type PaperCell = Schemas["PaperCell"];
export const CELL_TAG = "paper-cell:";

export function usePaperCells(enabled = true) {
  return useQuery({
    queryKey: ["paper-cells"],
    enabled,
    staleTime: 60_000,
    queryFn: () => unwrap(api.GET("/api/v1/paper/cells")),
  });
}

/** The cell a run was launched from, by its `paper-cell:` tag. */
export function cellOf(tags: string[]): string | null {
  const tag = tags.find((t) => t.startsWith(CELL_TAG));
  return tag ? tag.slice(CELL_TAG.length) : null;
}

function seeds(n: number): string {
  return `${n} seed${n === 1 ? "" : "s"}`;
}

/**
 * `-339.6 ± 12.0 std over 5 seeds` (the sample std, as the report), or why
 * there is none; seeds stored under earlier settings are named apart, never
 * in the mean.
 */
export function storedText(cell: PaperCell): string {
  const earlier = cell.earlier_results.length;
  const stale = earlier ? `${seeds(earlier)} made under earlier settings` : "";
  if (cell.score_mean === null || cell.score_mean === undefined) {
    return earlier ? `no current result (${stale})` : "no stored result yet";
  }
  const n = cell.results.length;
  const spread = cell.score_std !== null && cell.score_std !== undefined ? ` ± ${formatNumber(cell.score_std)} std` : "";
  return `${formatNumber(cell.score_mean)}${spread} over ${seeds(n)}${earlier ? `; ${stale} left out` : ""}`;
}

/** The option text of a cell in the Launch page's picker. */
export function cellLabel(cell: PaperCell): string {
  const labels = cell.label_fraction === null || cell.label_fraction === undefined ? "no labels" : `${Math.round(100 * cell.label_fraction)} % labeled`;
  return `${cell.method} · ${cell.env_id} · ${cell.dataset_key} · ${cell.total_timesteps.toLocaleString("en-US")} steps · ${labels} — stored ${storedText(cell)}`;
}

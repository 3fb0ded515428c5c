/** How the Compare page groups runs: by method, tag, a config field or not at all. */
import type { RunPublic } from "../../api/client";
import { flatten } from "../../lib/configDiff";

export type GroupBy = "algo" | "tag" | "field" | "run";
export const GROUP_LABEL: Record<GroupBy, string> = {
  algo: "method",
  tag: "tag",
  field: "config field",
  run: "nothing (each run)",
};

/** The groups a run belongs to: its method, each of its tags, the value of a
 * config field (`field`, dotted: `params.disc_lr`, what a sweep varied), or itself. */
export function groupsOf(run: RunPublic, by: GroupBy, field = ""): string[] {
  if (by === "algo") return [run.algo];
  if (by === "tag") return run.tags.length ? run.tags : ["(no tag)"];
  if (by === "field") {
    const value = flatten(run.config)[field];
    return [`${field}=${value ?? "(unset)"}`];
  }
  return [`run ${run.id}`];
}

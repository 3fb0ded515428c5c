/** Saving one of a run's files (`GET /runs/{id}/files/{name}`) as the browser's download. */
import { api } from "../../api/client";
import type { paths } from "../../api/schema";

export type RunFileName = paths["/api/v1/runs/{run_id}/files/{name}"]["get"]["parameters"]["path"]["name"];

/** Download the file under the name the service gives it; returns why not, or null. */
export async function saveRunFile(runId: number, name: RunFileName): Promise<string | null> {
  const answer = await api.GET("/api/v1/runs/{run_id}/files/{name}", {
    params: { path: { run_id: runId, name } },
    parseAs: "blob",
  });
  if (!answer.response.ok) {
    // openapi-fetch has read the error body already (JSON when it parses).
    const detail = (answer.error as { detail?: unknown } | undefined)?.detail;
    return typeof detail === "string" ? detail : `The ${name} could not be downloaded (${answer.response.status}).`;
  }
  const disposition = answer.response.headers.get("content-disposition") ?? "";
  const filename = /filename="([^"]+)"/.exec(disposition)?.[1] ?? `run-${runId}-${name}`;
  const url = URL.createObjectURL(answer.data as Blob);
  const link = document.createElement("a");
  link.href = url;
  link.download = filename;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
  return null;
}

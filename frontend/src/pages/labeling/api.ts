/** The labeling page's reads and writes on the service, with their query keys. */
import type { QueryClient } from "@tanstack/react-query";
import { api, unwrap, type Schemas } from "../../api/client";
import type { Operation } from "./history";

export type Segment = Schemas["SegmentPublic"];
export type LabelSet = Schemas["LabelSetPublic"];
export type Coverage = Schemas["Coverage"];
export type Suggestion = Schemas["Suggestion"];

export const keys = {
  sets: (datasetId: number) => ["label-sets", datasetId] as const,
  segments: (setId: number) => ["label-segments", setId] as const,
  coverage: (setId: number) => ["label-coverage", setId] as const,
  suggestion: (setId: number) => ["label-suggestion", setId] as const,
};

export const fetchSets = (datasetId: number) =>
  unwrap(api.GET("/api/v1/labels/sets", { params: { query: { dataset_id: datasetId } } }));

export const fetchSegments = (setId: number) =>
  unwrap(
    api.GET("/api/v1/labels/sets/{label_set_id}/segments", {
      params: { path: { label_set_id: setId } },
    }),
  );

export const fetchCoverage = (setId: number) =>
  unwrap(
    api.GET("/api/v1/labels/sets/{label_set_id}/coverage", {
      params: { path: { label_set_id: setId } },
    }),
  );

export const fetchSuggestion = (setId: number) =>
  unwrap(
    api.GET("/api/v1/labels/sets/{label_set_id}/suggestion", {
      params: { path: { label_set_id: setId }, query: { limit: 5 } },
    }),
  );

export const createSet = (datasetId: number, name: string, targetFraction: number) =>
  unwrap(
    api.POST("/api/v1/labels/sets", {
      body: { dataset_id: datasetId, name, target_fraction: targetFraction },
    }),
  );

export const newVersion = (setId: number) =>
  unwrap(
    api.POST("/api/v1/labels/sets/{label_set_id}/versions", {
      params: { path: { label_set_id: setId } },
    }),
  );

/** Carry out a change on the service; the row it leaves live (null for a delete). */
export async function perform(setId: number, op: Operation): Promise<Segment | null> {
  switch (op.op) {
    case "create":
      return unwrap(
        api.POST("/api/v1/labels/sets/{label_set_id}/segments", {
          params: { path: { label_set_id: setId } },
          body: op.segment,
        }),
      );
    case "edit":
      return unwrap(
        api.PATCH("/api/v1/labels/segments/{segment_id}", {
          params: { path: { segment_id: op.id } },
          body: { t0: op.t0, t1: op.t1, label: op.label },
        }),
      );
    case "delete":
      await unwrap(
        api.DELETE("/api/v1/labels/segments/{segment_id}", {
          params: { path: { segment_id: op.id } },
        }),
      );
      return null;
  }
}

/** Put a change's result into the cached segment list, and refresh what it moves. */
export function applyToCache(
  client: QueryClient,
  setId: number,
  removedId: number | undefined,
  added: Segment | null,
): void {
  client.setQueryData<Segment[]>(keys.segments(setId), (old = []) => {
    const kept = old.filter((s) => s.id !== removedId);
    return added ? [...kept, added].sort((a, b) => a.trajectory - b.trajectory || a.t0 - b.t0) : kept;
  });
  void client.invalidateQueries({ queryKey: keys.coverage(setId) });
  void client.invalidateQueries({ queryKey: keys.suggestion(setId) });
}

/** The campaign pages' reads and writes on the service, with their query keys. */
import { api, unwrap, writeHeaders, toApiError, type Schemas } from "../../api/client";

export type Campaign = Schemas["CampaignPublic"];
export type Item = Schemas["ItemPublic"];
export type Agreement = Schemas["AgreementPublic"];
export type CampaignCreate = Schemas["CampaignCreate"];
export type FileFormat = "json" | "csv" | "labelstudio";
export const FORMATS: { value: FileFormat; label: string }[] = [
  { value: "json", label: "PCAIL JSON" },
  { value: "csv", label: "CSV" },
  { value: "labelstudio", label: "Label Studio JSON" },
];

export const keys = {
  campaigns: (datasetId: number | null) => ["campaigns", datasetId] as const,
  campaign: (id: number) => ["campaign", id] as const,
  next: (id: number) => ["campaign-next", id] as const,
  agreement: (id: number) => ["campaign-agreement", id] as const,
  review: (id: number) => ["campaign-review", id] as const,
  labelers: ["campaign-labelers"] as const,
};

export const fetchCampaigns = (datasetId: number | null) =>
  unwrap(
    api.GET("/api/v1/campaigns", {
      params: { query: datasetId === null ? {} : { dataset_id: datasetId } },
    }),
  );

export const fetchLabelers = () => unwrap(api.GET("/api/v1/campaigns/labelers"));

export const createCampaign = (body: CampaignCreate) => unwrap(api.POST("/api/v1/campaigns", { body }));

const path = (id: number) => ({ params: { path: { campaign_id: id } } });

export const fetchCampaign = (id: number) => unwrap(api.GET("/api/v1/campaigns/{campaign_id}", path(id)));

export const fetchNext = (id: number) => unwrap(api.GET("/api/v1/campaigns/{campaign_id}/next", path(id)));

export const fetchAgreement = (id: number) =>
  unwrap(api.GET("/api/v1/campaigns/{campaign_id}/agreement", path(id)));

export const fetchReview = (id: number) =>
  unwrap(
    api.GET("/api/v1/campaigns/{campaign_id}/items", {
      params: { path: { campaign_id: id }, query: { status: "review" } },
    }),
  );

export const answer = (id: number, itemId: number, label: 0 | 1) =>
  unwrap(
    api.POST("/api/v1/campaigns/{campaign_id}/items/{item_id}/answer", {
      params: { path: { campaign_id: id, item_id: itemId } },
      body: { label },
    }),
  );

export const resolve = (id: number, itemId: number, label: 0 | 1) =>
  unwrap(
    api.POST("/api/v1/campaigns/{campaign_id}/items/{item_id}/resolve", {
      params: { path: { campaign_id: id, item_id: itemId } },
      body: { label },
    }),
  );

export const freeze = (id: number) => unwrap(api.POST("/api/v1/campaigns/{campaign_id}/freeze", path(id)));

export const campaignExportUrl = (id: number, format: FileFormat) =>
  `/api/v1/campaigns/${id}/export?format=${format}`;

export const labelSetExportUrl = (id: number, format: FileFormat) =>
  `/api/v1/labels/sets/${id}/export?format=${format}`;

/** Upload a label-set or campaign file; the made row, or the service's error. */
export async function importFile(
  kind: "label set" | "campaign",
  form: { file: File; datasetId: number; name: string; format: FileFormat },
): Promise<{ id: number; name: string }> {
  const body = new FormData();
  body.set("file", form.file);
  body.set("dataset_id", String(form.datasetId));
  body.set("name", form.name);
  body.set("format", form.format);
  const url = kind === "campaign" ? "/api/v1/campaigns/import" : "/api/v1/labels/sets/import";
  const response = await fetch(url, { method: "POST", body, headers: writeHeaders(), credentials: "same-origin" });
  const data: unknown = await response.json().catch(() => null);
  if (!response.ok) throw toApiError(response.status, data);
  return data as { id: number; name: string };
}

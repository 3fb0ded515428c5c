/**
 * The run's config as the downloaded config.json names it: its dataset by
 * its registry name when bundled or a suite's (`suite/pendulum-pngail`),
 * else by its content (`sha256:<hex>`), never by the server's path
 * (`portable_config` in pcail_service/api/routes/run_files.py).
 */
import { useQuery } from "@tanstack/react-query";
import { api, unwrap, type RunPublic, type Schemas } from "../../api/client";

type Dataset = Pick<Schemas["DatasetPublic"], "name" | "source" | "content_hash">;

/** `config` with its dataset named as the download names it. */
export function portableConfig(config: Record<string, unknown>, dataset: Dataset | undefined): Record<string, unknown> {
  if (!dataset) return config;
  const portable = dataset.source === "bundled" || dataset.source === "suite";
  return { ...config, dataset: portable ? dataset.name : `sha256:${dataset.content_hash}` };
}

export function RunConfig({ run }: { run: RunPublic }) {
  const id = run.dataset_id;
  const dataset = useQuery({
    queryKey: ["dataset", id],
    enabled: id != null,
    staleTime: Infinity,
    queryFn: () => unwrap(api.GET("/api/v1/datasets/{dataset_id}", { params: { path: { dataset_id: id! } } })),
  });
  const config = run.config as Record<string, unknown>;
  const named = id == null ? config : dataset.data ? portableConfig(config, dataset.data) : { ...config, dataset: `dataset #${id}` };
  return (
    <pre className="log" aria-label="Run config">
      {JSON.stringify(named, null, 2)}
    </pre>
  );
}

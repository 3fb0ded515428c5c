/**
 * Upload a demonstration file under a name: the form says which files and
 * arrays it takes (docs/datasets.md, "Your own demonstrations") and the task
 * is one of the service's (`GET /envs`), for a file that names none.
 */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useRef, useState, type FormEvent } from "react";
import { api, toApiError, unwrap, writeHeaders } from "../../api/client";

/** docs/datasets.md's complete example of a file of one's own. */
export const EXAMPLE = `import numpy as np

rng = np.random.default_rng(0)
np.savez(
    "mine.npz",
    obs=rng.normal(size=(200, 3)).astype(np.float32),   # Pendulum: 3 numbers
    acts=rng.uniform(-2, 2, size=(200, 1)).astype(np.float32),
    episode_starts=np.array([0, 100]),                  # two episodes
    confidence=np.r_[np.ones(100), np.zeros(100)],      # optional
)`;

type Props = { onUploaded: (datasetId: number) => void };
type Uploaded = { id: number; name?: string; env_id?: string; n_trajectories?: number; n_transitions?: number };

/** `Added "mine": 5 Pendulum-v1 trajectories, 1,000 steps.` */
export function uploadedText(made: Uploaded): string {
  const n = made.n_trajectories ?? 0;
  const steps = (made.n_transitions ?? 0).toLocaleString("en-US");
  return `Added "${made.name ?? `dataset ${made.id}`}": ${n} ${made.env_id ?? ""} ${n === 1 ? "trajectory" : "trajectories"}, ${steps} steps.`;
}

async function upload(file: File, name: string, envId: string): Promise<Uploaded> {
  const body = new FormData();
  body.set("file", file);
  body.set("name", name);
  if (envId) body.set("env_id", envId);
  const response = await fetch("/api/v1/datasets/upload", {
    method: "POST",
    body,
    headers: writeHeaders(),
  });
  const payload: unknown = await response.json().catch(() => null);
  if (!response.ok) throw toApiError(response.status, payload);
  return payload as Uploaded;
}

export function UploadForm({ onUploaded }: Props) {
  const client = useQueryClient();
  const [file, setFile] = useState<File | null>(null);
  const [name, setName] = useState("");
  const [envId, setEnvId] = useState("");
  const envs = useQuery({ queryKey: ["envs"], queryFn: () => unwrap(api.GET("/api/v1/envs")), staleTime: Infinity });
  const formRef = useRef<HTMLFormElement>(null);
  const [done, setDone] = useState<string | null>(null);
  const send = useMutation({
    mutationFn: () => upload(file as File, name, envId),
    onMutate: () => setDone(null),
    onSuccess: (made) => {
      setDone(uploadedText(made));
      void client.invalidateQueries({ queryKey: ["datasets"] });
      formRef.current?.reset();
      setFile(null);
      setName("");
      setEnvId("");
      onUploaded(made.id);
    },
  });
  const submit = (e: FormEvent) => {
    e.preventDefault();
    if (file && name) send.mutate();
  };
  return (
    <form ref={formRef} className="panel upload" onSubmit={submit} aria-label="Upload a dataset">
      <div className="doc" data-testid="upload-formats">
        <p>
          Takes a <code>.npz</code> or HDF5 (<code>.h5</code>, <code>.hdf5</code>) file of per-step arrays in
          trajectory order: <code>obs</code> and <code>acts</code> (required), <code>episode_starts</code> (the first
          row of each episode), and optionally <code>next_obs</code>, <code>terminated</code>/<code>truncated</code>,{" "}
          <code>rews</code>, <code>confidence</code> (in [0, 1]) and <code>labels</code>; a <code>meta</code> entry
          (with the task) is optional. A 2IWIL <code>.npy</code> mixture uploads as it is.
        </p>
        <details>
          <summary>Example (docs/datasets.md, "Your own demonstrations")</summary>
          <pre aria-label="Example upload">{EXAMPLE}</pre>
        </details>
      </div>
      <div className="toolbar">
        <label>
          Dataset file
          <input
            type="file"
            accept=".npz,.npy,.h5,.hdf5"
            onChange={(e) => {
              const picked = e.target.files?.[0] ?? null;
              setFile(picked);
              if (picked && !name) setName(picked.name.replace(/\.[^.]+$/, ""));
            }}
          />
        </label>
        <label>
          Name
          <input value={name} onChange={(e) => setName(e.target.value)} maxLength={200} />
        </label>
        <label>
          Task (when the file has none)
          <select value={envId} onChange={(e) => setEnvId(e.target.value)}>
            <option value="">the file's own</option>
            {(envs.data ?? []).map((e) => (
              <option key={e.env_id} value={e.env_id}>
                {e.env_id}
              </option>
            ))}
          </select>
        </label>
        <button type="submit" className="primary" disabled={!file || !name || send.isPending}>
          Upload
        </button>
        {done && (
          <span role="status" className="ok">
            {done}
          </span>
        )}
        {send.error && (
          <span role="alert" className="error">
            {send.error.message}
          </span>
        )}
      </div>
    </form>
  );
}

/** Upload a demonstration file (any format the service reads) under a name. */
import { useMutation, useQueryClient } from "@tanstack/react-query";
import { useRef, useState, type FormEvent } from "react";
import { toApiError, writeHeaders } from "../../api/client";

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
    <form ref={formRef} className="panel toolbar upload" onSubmit={submit} aria-label="Upload a dataset">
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
        <input value={envId} onChange={(e) => setEnvId(e.target.value)} placeholder="Hopper-v5" />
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
    </form>
  );
}

/** The run's config as a file for `pcail train --config`, in YAML or TOML. */
import { useState } from "react";
import type { RunPublic } from "../../api/client";
import { saveRunFile } from "./download";

const FORMATS = [
  { name: "config.yaml", label: "Download as YAML" },
  { name: "config.toml", label: "Download as TOML" },
] as const;

export function ConfigDownload({ run }: { run: RunPublic }) {
  const [problem, setProblem] = useState<string | null>(null);
  async function download(name: (typeof FORMATS)[number]["name"]) {
    setProblem(null);
    setProblem(await saveRunFile(run.id, name));
  }
  return (
    <div>
      <div className="toolbar">
        {FORMATS.map((f) => (
          <button key={f.name} type="button" onClick={() => download(f.name)}>
            {f.label}
          </button>
        ))}
        <span className="muted">
          trains again as it is with <code>pcail train --config run-{run.id}-config.yaml</code> (a dataset that
          is not bundled is named by its content: give your copy's path)
        </span>
      </div>
      {problem && <p role="alert" className="error">{problem}</p>}
    </div>
  );
}

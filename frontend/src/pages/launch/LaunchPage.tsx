/**
 * Launch: a form generated from the algorithm's config fields (defaults
 * shown, values checked before submit as the server checks them), dataset
 * and label-set pickers, seeds, and a sweep over algorithms x envs x seeds x
 * the values of any config fields.
 * `?from=<run id>` (Clone in the runs table) starts from that run's config.
 */
import { useQuery } from "@tanstack/react-query";
import { useEffect, useMemo, useState, type FormEvent } from "react";
import { useNavigate, useSearchParams } from "react-router-dom";
import { ApiError, api, unwrap } from "../../api/client";
import { TaskFacts } from "../../components/TaskFacts";
import { formatDuration } from "../../lib/format";
import { cellLabel, storedText, usePaperCells, type PaperCell } from "../../lib/paperCells";
import { FieldInput } from "./FieldInput";
import { defaultDataset, expectedText, presetValues, scheduleWarning, type TaskPresets } from "./presets";
import {
  LABEL_FIELDS,
  PICKED,
  buildConfig,
  initialValues,
  parseSeeds,
  parseSweptFields,
  problems as findProblems,
  type ConfigField,
  type Values,
} from "./form";

const NAME_LIMIT = 200;
const GROUPS: { group: string; title: string; open: boolean }[] = [
  { group: "config", title: "Run", open: true },
  { group: "ppo", title: "PPO (the environment's defaults)", open: false },
  { group: "params", title: "Method hyper-parameters", open: false },
];

export function LaunchPage() {
  const navigate = useNavigate();
  const [params] = useSearchParams();
  const fromId = Number(params.get("from")) || null;

  const algorithms = useQuery({ queryKey: ["algorithms"], queryFn: () => unwrap(api.GET("/api/v1/algorithms")), staleTime: Infinity });
  const envs = useQuery({ queryKey: ["envs"], queryFn: () => unwrap(api.GET("/api/v1/envs")), staleTime: Infinity });
  const datasets = useQuery({
    queryKey: ["datasets", "all"],
    queryFn: () => unwrap(api.GET("/api/v1/datasets", { params: { query: { limit: 500 } } })),
  });
  const presetList = useQuery({
    queryKey: ["presets"],
    queryFn: () => unwrap(api.GET("/api/v1/presets")) as Promise<TaskPresets[]>,
    staleTime: Infinity,
  });
  const source = useQuery({
    queryKey: ["run", fromId],
    enabled: fromId !== null,
    queryFn: () => unwrap(api.GET("/api/v1/runs/{run_id}", { params: { path: { run_id: fromId! } } })),
  });

  const [sweep, setSweep] = useState(false);
  const [algo, setAlgo] = useState("pcail");
  const [envId, setEnvId] = useState("Pendulum-v1");
  const [sweepAlgos, setSweepAlgos] = useState<Set<string>>(new Set(["pcail"]));
  const [sweepEnvs, setSweepEnvs] = useState<Set<string>>(new Set(["Pendulum-v1"]));
  const [datasetId, setDatasetId] = useState<number | null>(null);
  const [sweepDatasets, setSweepDatasets] = useState<Record<string, number>>({});
  const [sweptText, setSweptText] = useState("");
  const swept = parseSweptFields(sweptText);
  const sweptCombinations = Object.values(swept.fields).reduce((n, values) => n * values.length, 1);
  const [labelSetId, setLabelSetId] = useState<number | null>(null);
  const [seedsText, setSeedsText] = useState("0");
  const [name, setName] = useState("");
  const [tagsText, setTagsText] = useState("");
  const [values, setValues] = useState<Values>({});
  const [touched, setTouched] = useState<Set<string>>(new Set());
  const [submitted, setSubmitted] = useState(false);
  const [serverError, setServerError] = useState<ApiError | null>(null);
  const [busy, setBusy] = useState(false);
  const [loadedFrom, setLoadedFrom] = useState<number | null>(null);
  /** The chosen budget: a preset's name, or "custom" once the budget is edited (or cloned). */
  const [preset, setPreset] = useState<string>(fromId !== null ? "custom" : "quick");
  const cells = usePaperCells();
  const [cellKey, setCellKey] = useState("");
  /** A paper cell being applied: its config fills the form once its method's fields are loaded. */
  const [pendingCell, setPendingCell] = useState<PaperCell | null>(null);
  const [fromCell, setFromCell] = useState<PaperCell | null>(null);
  const task = presetList.data?.find((t) => t.env_id === envId);

  const fields: ConfigField[] = useMemo(
    () => algorithms.data?.find((a) => a.name === algo)?.fields ?? algorithms.data?.[0]?.fields ?? [],
    [algorithms.data, algo],
  );
  const ppoDefaults = useMemo(
    () => (envs.data?.find((e) => e.env_id === envId)?.ppo_defaults ?? {}) as Record<string, unknown>,
    [envs.data, envId],
  );
  const defaults = useMemo(() => initialValues(fields, ppoDefaults), [fields, ppoDefaults]);
  const readsLabels = algorithms.data?.find((a) => a.name === algo)?.reads_labels ?? true;

  // Start from the defaults (the environment's PPO ones), or from the cloned run.
  useEffect(() => {
    if (fields.length === 0) return;
    if (fromId !== null && source.data && loadedFrom !== fromId) {
      const config = source.data.config as Record<string, unknown>;
      setAlgo(source.data.algo);
      setEnvId(source.data.env_id);
      setDatasetId(source.data.dataset_id ?? null);
      setLabelSetId(source.data.label_set_id ?? null);
      setSeedsText(String(config.seed ?? 0));
      setName(source.data.name ? `${source.data.name} (clone)` : "");
      setTagsText(((config.tags as string[] | undefined) ?? []).join(", "));
      setValues(initialValues(fields, ppoDefaults, config));
      setLoadedFrom(fromId);
    } else if (fromId === null) {
      setValues((old) => ({ ...defaults, ...Object.fromEntries(Object.entries(old).filter(([k]) => touched.has(k))) }));
    }
    // Re-run when the field list, env defaults or the source change, not on each keystroke.
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [fields, defaults, source.data, fromId]);

  // The paper's cell: its method, task, dataset, budget and settings.
  useEffect(() => {
    if (!pendingCell || fields.length === 0 || algorithms.data?.find((a) => a.name === algo)?.fields !== fields) return;
    setValues(initialValues(fields, ppoDefaults, pendingCell.config));
    setPendingCell(null);
  }, [pendingCell, fields, ppoDefaults, algo, algorithms.data]);

  function applyCell(cell: PaperCell) {
    const config = cell.config as { algo: string; tags?: string[] };
    setSweep(false);
    setAlgo(config.algo);
    setEnvId(cell.env_id);
    setDatasetId(cell.dataset_id ?? null);
    setLabelSetId(null);
    setPreset("custom");
    setSeedsText("0");
    setName(`paper-core ${cell.cell}`);
    setTagsText((config.tags ?? []).join(", "));
    setPendingCell(cell);
    setFromCell(cell);
  }

  // A preset fills in the budget (and follows the task); editing the budget makes it "custom".
  useEffect(() => {
    const chosen = task?.presets.find((p) => p.name === preset);
    if (!chosen || fields.length === 0) return;
    setValues((old) => ({ ...old, ...presetValues(chosen) }));
  }, [task, preset, fields, defaults]);

  const matching = (env: string) => datasets.data?.data.filter((d) => d.env_id === env) ?? [];
  useEffect(() => {
    const current = datasets.data?.data.find((d) => d.id === datasetId);
    if (!current || current.env_id !== envId) {
      setDatasetId(defaultDataset(datasets.data?.data ?? [], envId)?.id ?? null);
      setLabelSetId(null);
    }
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [datasets.data, envId]);

  const labelSets = useQuery({
    queryKey: ["label-sets", datasetId],
    enabled: datasetId !== null && !sweep,
    queryFn: () => unwrap(api.GET("/api/v1/labels/sets", { params: { query: { dataset_id: datasetId! } } })),
  });

  const problems = findProblems(fields, values);
  let seeds: number[] = [];
  let seedProblem: string | null = null;
  try {
    seeds = parseSeeds(seedsText);
  } catch (exc) {
    seedProblem = (exc as Error).message;
  }
  const datasetProblem = sweep
    ? [...sweepEnvs].filter((e) => !sweepDatasets[e] && !matching(e)[0]).map((e) => `no dataset for ${e}`)[0] ?? null
    : datasetId === null
      ? matching(envId).length === 0
        ? `there is no ${envId} dataset yet (see below)`
        : "choose a dataset"
      : null;
  const sweepProblem = !sweep
    ? null
    : sweepAlgos.size === 0 || sweepEnvs.size === 0
      ? "choose at least one algorithm and one environment"
      : swept.problem && `Swept fields, ${swept.problem}`;
  const shown = (fieldName: string) => submitted || touched.has(fieldName);
  const serverFields = serverError?.fields ?? {};

  async function submit(event: FormEvent) {
    event.preventDefault();
    setSubmitted(true);
    setServerError(null);
    if (Object.keys(problems).length || seedProblem || datasetProblem || sweepProblem) {
      const first = document.querySelector<HTMLElement>("[aria-invalid='true']");
      first?.focus();
      return;
    }
    const tags = tagsText.split(",").map((t) => t.trim()).filter(Boolean);
    const config = { ...buildConfig(fields, values, ppoDefaults), tags };
    setBusy(true);
    try {
      if (sweep) {
        const envList = [...sweepEnvs];
        const byEnv = Object.fromEntries(
          envList.map((e) => {
            const id = sweepDatasets[e] ?? matching(e)[0]?.id;
            return [e, datasets.data!.data.find((d) => d.id === id)!.path ?? ""]; // researchers see paths
          }),
        );
        const made = await unwrap(
          api.POST("/api/v1/sweeps", {
            body: {
              name: name || "sweep",
              base: config,
              algos: [...sweepAlgos],
              envs: envList,
              seeds,
              datasets: byEnv,
              fields: swept.fields,
            },
          }),
        );
        navigate(`/runs?sweep_id=${made.id}`);
        return;
      }
      const created: number[] = [];
      for (const seed of seeds) {
        const full = { ...config, algo, env_id: envId, seed };
        const sameData = source.data && source.data.dataset_id === datasetId && (source.data.label_set_id ?? null) === labelSetId;
        const run =
          fromId !== null && sameData && seeds.length === 1
            ? await unwrap(
                api.POST("/api/v1/runs/{run_id}/clone", {
                  params: { path: { run_id: fromId } },
                  body: { name, changes: { ...full, dataset: source.data!.config.dataset } },
                }),
              )
            : await unwrap(
                api.POST("/api/v1/runs", {
                  body: { name, config: full, dataset_id: datasetId, label_set_id: readsLabels ? labelSetId : null },
                }),
              );
        created.push(run.id);
      }
      navigate(created.length === 1 ? `/runs/${created[0]}` : `/runs?q=${encodeURIComponent(name)}`);
    } catch (exc) {
      setServerError(exc instanceof ApiError ? exc : new ApiError(0, (exc as Error).message));
    } finally {
      setBusy(false);
    }
  }

  function toggle(set: Set<string>, value: string, apply: (s: Set<string>) => void) {
    const next = new Set(set);
    if (next.has(value)) next.delete(value);
    else next.add(value);
    apply(next);
  }

  if (algorithms.isLoading || envs.isLoading) return <p aria-busy="true">Loading the launch form…</p>;
  const algoNames = algorithms.data?.map((a) => a.name) ?? [];
  const envNames = envs.data?.map((e) => e.env_id) ?? [];
  const pickerProblem = (name: string) => serverFields[name];

  return (
    <form onSubmit={submit} aria-labelledby="launch-title" noValidate>
      <h1 id="launch-title">{fromId ? `Launch a clone of run ${fromId}` : "Launch a run"}</h1>
      {serverError && Object.keys(serverError.fields).length === 0 && (
        <p role="alert" className="error">
          The service refused the launch: {serverError.message}
        </p>
      )}
      {serverError && Object.keys(serverError.fields).length > 0 && (
        <p role="status" className="error">
          The service refused the launch; the field it names is marked below.
        </p>
      )}
      {cells.data && cells.data.length > 0 && (
        <div className="panel paper-cell" aria-labelledby="paper-cell-title">
          <h2 id="paper-cell-title">The paper's cell</h2>
          <p className="doc">
            Start one seed of a <code>paper-core</code> cell: its task, dataset, budget and settings. The run's page then
            shows the stored paper-core result beside it.
          </p>
          <div className="toolbar">
            <select aria-label="Paper cell" value={cellKey} onChange={(e) => setCellKey(e.target.value)} className="cell-picker">
              <option value="">choose a cell…</option>
              {[...new Set(cells.data.map((c) => c.env_id))].map((env) => (
                <optgroup key={env} label={env}>
                  {cells.data!
                    .filter((c) => c.env_id === env)
                    .map((c) => (
                      <option key={c.cell} value={c.cell} disabled={c.dataset_id === null}>
                        {cellLabel(c)}
                        {c.dataset_id === null ? " (dataset not here)" : ""}
                      </option>
                    ))}
                </optgroup>
              ))}
            </select>
            <button
              type="button"
              disabled={!cellKey}
              onClick={() => {
                const cell = cells.data!.find((c) => c.cell === cellKey);
                if (cell) applyCell(cell);
              }}
            >
              Use the paper's cell
            </button>
          </div>
          {cells.data.some((c) => c.dataset_id === null) && (
            <p className="muted">
              Cells marked "dataset not here" need the public files: run <code>pcail data fetch</code> on the server and
              restart it.
            </p>
          )}
          {fromCell && (
            <p role="status" data-testid="paper-cell-chosen">
              From paper-core cell <strong>{fromCell.cell}</strong> ({fromCell.dataset_title}): stored result{" "}
              {storedText(fromCell)}.
            </p>
          )}
        </div>
      )}
      <div className="panel">
        <fieldset className="toolbar">
          <legend>Mode</legend>
          <label>
            <input type="radio" name="mode" checked={!sweep} onChange={() => setSweep(false)} /> Single run
          </label>
          <label>
            <input type="radio" name="mode" checked={sweep} onChange={() => setSweep(true)} /> Sweep (algorithms × environments × seeds × any fields)
          </label>
        </fieldset>
        {!sweep ? (
          <div className="form-grid">
            <div className="field">
              <label htmlFor="pick-algo">Algorithm</label>
              <select id="pick-algo" value={algo} onChange={(e) => setAlgo(e.target.value)}>
                {algoNames.map((a) => (
                  <option key={a}>{a}</option>
                ))}
              </select>
            </div>
            <div className="field">
              <label htmlFor="pick-env">Environment</label>
              <select id="pick-env" value={envId} onChange={(e) => setEnvId(e.target.value)}>
                {envNames.map((e) => (
                  <option key={e}>{e}</option>
                ))}
              </select>
              <TaskFacts envId={envId} />
            </div>
            <div className="field">
              <label htmlFor="pick-dataset">Dataset</label>
              <select
                id="pick-dataset"
                value={datasetId ?? ""}
                aria-invalid={(submitted && datasetProblem) || pickerProblem("dataset") || pickerProblem("dataset_id") ? true : undefined}
                onChange={(e) => {
                  setDatasetId(e.target.value ? Number(e.target.value) : null);
                  setLabelSetId(null);
                }}
              >
                <option value="">{matching(envId).length ? "choose…" : `no ${envId} dataset`}</option>
                {matching(envId).map((d) => (
                  <option key={d.id} value={d.id}>
                    {d.name} ({d.n_trajectories} trajectories{d.source === "bundled" ? ", bundled" : ""})
                  </option>
                ))}
              </select>
              {datasets.data && matching(envId).length === 0 && <NoDataHint env={envId} />}
              {submitted && datasetProblem && <span className="problem" role="alert">dataset: {datasetProblem}</span>}
              {(pickerProblem("dataset") || pickerProblem("dataset_id")) && (
                <span className="problem" role="alert">
                  {pickerProblem("dataset") ?? pickerProblem("dataset_id")}
                </span>
              )}
            </div>
            {readsLabels ? (
            <div className="field">
              <label htmlFor="pick-labels">Label set</label>
              <select
                id="pick-labels"
                value={labelSetId ?? ""}
                onChange={(e) => setLabelSetId(e.target.value ? Number(e.target.value) : null)}
              >
                <option value="">none: simulate label_fraction</option>
                {labelSets.data?.map((s) => (
                  <option key={s.id} value={s.id}>
                    {s.name} v{s.version}
                  </option>
                ))}
              </select>
              {pickerProblem("label_set_id") && <span className="problem" role="alert">{pickerProblem("label_set_id")}</span>}
            </div>
            ) : (
              <p className="field muted" data-testid="no-labels">
                {algo} reads no labels: no label set or label fraction to choose.
              </p>
            )}
          </div>
        ) : (
          <div className="form-grid">
            <fieldset>
              <legend>Algorithms</legend>
              {algoNames.map((a) => (
                <label key={a} className="check">
                  <input type="checkbox" checked={sweepAlgos.has(a)} onChange={() => toggle(sweepAlgos, a, setSweepAlgos)} /> {a}
                </label>
              ))}
            </fieldset>
            <fieldset>
              <legend>Environments and their datasets</legend>
              {envNames.map((e) => (
                <div key={e} className="check">
                  <label>
                    <input type="checkbox" checked={sweepEnvs.has(e)} onChange={() => toggle(sweepEnvs, e, setSweepEnvs)} /> {e}
                  </label>
                  {sweepEnvs.has(e) && (
                    <select
                      aria-label={`Dataset for ${e}`}
                      value={sweepDatasets[e] ?? matching(e)[0]?.id ?? ""}
                      onChange={(ev) => setSweepDatasets({ ...sweepDatasets, [e]: Number(ev.target.value) })}
                    >
                      {matching(e).length === 0 && <option value="">no dataset for {e}</option>}
                      {matching(e).map((d) => (
                        <option key={d.id} value={d.id}>
                          {d.name}
                        </option>
                      ))}
                    </select>
                  )}
                </div>
              ))}
            </fieldset>
            <label className="wide">
              Swept fields (optional): one config field a line, then its values
              <textarea
                aria-label="Swept fields"
                rows={3}
                value={sweptText}
                placeholder={"params.disc_lr = 1e-4, 3e-4\nppo.n_steps = 256, 512"}
                onChange={(e) => setSweptText(e.target.value)}
              />
              <span className="muted">
                every combination of these values is run for each algorithm, environment and seed; Compare groups
                them by the field
              </span>
            </label>
            {submitted && (sweepProblem || datasetProblem) && (
              <p className="problem" role="alert">
                {sweepProblem ?? datasetProblem}
              </p>
            )}
          </div>
        )}
        <fieldset className="presets" aria-describedby="budget-doc">
          <legend>Budget</legend>
          {task?.presets.map((p) => (
            <label key={p.name} className="preset">
              <input type="radio" name="preset" checked={preset === p.name} onChange={() => setPreset(p.name)} />{" "}
              <strong>{p.label}</strong>: {p.total_timesteps.toLocaleString("en-US")} timesteps, an evaluation every{" "}
              {p.eval_every} iterations, <span className="expected">about {formatDuration(p.expected_s)}</span>
              <span className="doc">{p.explanation}</span>
            </label>
          ))}
          <label className="preset">
            <input type="radio" name="preset" checked={preset === "custom"} onChange={() => setPreset("custom")} /> <strong>Custom</strong>:
            the total_timesteps and eval_every below
          </label>
          <p className="doc" id="budget-doc" data-testid="budget-expected">
            This run: {values.total_timesteps ? Number(values.total_timesteps).toLocaleString("en-US") : "?"} timesteps,{" "}
            {expectedText(values, task)}.
          </p>
          {!sweep && scheduleWarning(algo, values, task) && (
            <p className="warning" role="note" data-testid="schedule-warning">
              {scheduleWarning(algo, values, task)}
            </p>
          )}
        </fieldset>
        <div className="form-grid" style={{ marginTop: "0.7rem" }}>
          <div className="field">
            <label htmlFor="pick-seeds">Seeds</label>
            <input
              id="pick-seeds"
              value={seedsText}
              aria-invalid={seedProblem ? true : undefined}
              aria-describedby="pick-seeds-doc"
              onChange={(e) => setSeedsText(e.target.value)}
            />
            <span className="doc" id="pick-seeds-doc">
              One run per seed: 0, or 0, 1, 2, or 0-4
            </span>
            {seedProblem && (
              <span className="problem" role="alert">
                seeds: {seedProblem}
              </span>
            )}
          </div>
          <div className="field">
            <label htmlFor="pick-name">Run name</label>
            <input
              id="pick-name"
              value={name}
              maxLength={NAME_LIMIT}
              aria-describedby="pick-name-doc"
              onChange={(e) => setName(e.target.value)}
            />
            <span className="doc" id="pick-name-doc">
              At most {NAME_LIMIT} characters ({NAME_LIMIT - name.length} left)
            </span>
          </div>
          <div className="field">
            <label htmlFor="pick-tags">Tags</label>
            <input id="pick-tags" value={tagsText} onChange={(e) => setTagsText(e.target.value)} aria-describedby="pick-tags-doc" />
            <span className="doc" id="pick-tags-doc">
              Comma-separated
            </span>
          </div>
        </div>
      </div>
      {GROUPS.map(({ group, title, open }) => (
        <details key={group} className="panel" open={open || (submitted && fields.some((f) => f.group === group && problems[f.name]))}>
          <summary>{title}</summary>
          <div className="form-grid">
            {fields
              .filter((f) => f.group === group && !PICKED.has(f.name) && (readsLabels || !LABEL_FIELDS.has(f.name)))
              .map((f) => (
                <FieldInput
                  key={f.name}
                  field={f}
                  value={values[f.name] ?? ""}
                  defaultText={defaults[f.name] ?? ""}
                  problem={(shown(f.name) ? problems[f.name] : null) ?? serverFields[f.name] ?? null}
                  onChange={(v) => {
                    setValues({ ...values, [f.name]: v });
                    setTouched(new Set(touched).add(f.name));
                    if (f.name === "total_timesteps" || f.name === "eval_every") setPreset("custom");
                  }}
                />
              ))}
          </div>
        </details>
      ))}
      <div className="toolbar">
        <button type="submit" className="primary" disabled={busy}>
          {sweep ? "Launch sweep" : seeds.length > 1 ? `Launch ${seeds.length} runs` : "Launch"}
        </button>
        <span className="muted">
          {sweep ? `${sweepAlgos.size * sweepEnvs.size * Math.max(seeds.length, 1) * sweptCombinations} runs` : ""}
        </span>
      </div>
    </form>
  );
}

/** Where to get demonstrations for a task that has none registered. */
function NoDataHint({ env }: { env: string }) {
  const v2 = env.replace(/-v5$/, "-v2");
  return (
    <div className="doc no-data" role="note">
      No {env} demonstrations are registered. Public ones: the 2IWIL mixtures (
      <code>demonstrations/{v2}_mixture.npy</code> of kristery/Imitation-Learning-from-Imperfect-Demonstration) upload
      as they are on the <a href="/datasets">Datasets</a> page; a Minari dataset imports on the server with{" "}
      <code>pcail data import NAME --format minari --out OUT.npz</code>, then <code>POST /datasets</code> registers it
      (docs/datasets.md).
    </div>
  );
}

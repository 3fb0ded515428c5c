/**
 * Labeling campaigns: a researcher opens one (share, segment length,
 * labelers, overlap, rule, hidden gold items), each labeler works through
 * their queue, the researcher reads the agreement, reviews disagreements
 * and freezes the consensus into a label set; label sets and campaigns
 * export and import as files. The choice lives in the URL
 * (`/campaigns?dataset=1&campaign=2`).
 */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useState, type FormEvent } from "react";
import { Link, useSearchParams } from "react-router-dom";
import { api, unwrap } from "../../api/client";
import { useAuth } from "../../auth";
import { fetchSets } from "../labeling/api";
import { AgreementPanel } from "./AgreementPanel";
import {
  FORMATS,
  answer,
  campaignExportUrl,
  createCampaign,
  fetchAgreement,
  fetchCampaign,
  fetchCampaigns,
  fetchLabelers,
  fetchNext,
  fetchReview,
  freeze,
  importFile,
  keys,
  labelSetExportUrl,
  resolve,
  type Campaign,
  type FileFormat,
  type Item,
} from "./api";
import { ItemView } from "./ItemView";
import "./campaigns.css";

const numberOf = (value: string | null) => (value === null || value === "" ? null : Number(value));

function NewCampaign({ datasetId, onMade }: { datasetId: number; onMade: (c: Campaign) => void }) {
  const client = useQueryClient();
  const people = useQuery({ queryKey: keys.labelers, queryFn: fetchLabelers });
  const [name, setName] = useState("campaign");
  const [fraction, setFraction] = useState(0.2);
  const [segment, setSegment] = useState(20);
  const [overlap, setOverlap] = useState(0.2);
  const [raters, setRaters] = useState(2);
  const [rule, setRule] = useState<"majority" | "unanimous">("majority");
  const [gold, setGold] = useState(0);
  const [suggestion, setSuggestion] = useState(true);
  const [chosen, setChosen] = useState<number[]>([]);
  const make = useMutation({
    mutationFn: () =>
      createCampaign({
        dataset_id: datasetId,
        name,
        fraction,
        segment_length: segment,
        overlap,
        raters,
        rule,
        gold_items: gold,
        use_suggestion: suggestion,
        seed: 0,
        labelers: chosen,
      }),
    onSuccess: (made) => {
      void client.invalidateQueries({ queryKey: ["campaigns"] });
      onMade(made);
    },
  });
  const submit = (e: FormEvent) => {
    e.preventDefault();
    make.mutate();
  };
  const toggle = (id: number) => setChosen((c) => (c.includes(id) ? c.filter((x) => x !== id) : [...c, id]));
  return (
    <form className="panel" onSubmit={submit} aria-label="New campaign">
      <h2>New campaign</h2>
      <div className="toolbar">
        <label>
          Campaign name
          <input value={name} onChange={(e) => setName(e.target.value)} required maxLength={200} />
        </label>
        <label>
          Share to label
          <input type="number" min={0.01} max={1} step={0.01} value={fraction} onChange={(e) => setFraction(e.target.valueAsNumber)} />
        </label>
        <label>
          Segment length
          <input type="number" min={1} step={1} value={segment} onChange={(e) => setSegment(e.target.valueAsNumber)} />
        </label>
        <label>
          Overlap
          <input type="number" min={0} max={1} step={0.05} value={overlap} onChange={(e) => setOverlap(e.target.valueAsNumber)} />
        </label>
        <label>
          Labelers per overlapped item
          <input type="number" min={2} max={20} step={1} value={raters} onChange={(e) => setRaters(e.target.valueAsNumber)} />
        </label>
        <label>
          Consensus rule
          <select value={rule} onChange={(e) => setRule(e.target.value as "majority" | "unanimous")}>
            <option value="majority">majority</option>
            <option value="unanimous">unanimous, else review</option>
          </select>
        </label>
        <label>
          Hidden gold items
          <input type="number" min={0} step={1} value={gold} onChange={(e) => setGold(e.target.valueAsNumber)} />
        </label>
        <label className="inline">
          <input type="checkbox" checked={suggestion} onChange={(e) => setSuggestion(e.target.checked)} /> Order queues by
          the suggestion
        </label>
      </div>
      <fieldset className="toolbar" aria-label="Labelers">
        <legend>Labelers</legend>
        {people.data?.map((u) => (
          <label key={u.id}>
            <input type="checkbox" checked={chosen.includes(u.id)} onChange={() => toggle(u.id)} /> {u.email}
          </label>
        ))}
      </fieldset>
      <button type="submit" className="primary" disabled={make.isPending || chosen.length === 0}>
        Open campaign
      </button>
      {make.error && (
        <span role="alert" className="error">
          {make.error.message}
        </span>
      )}
    </form>
  );
}

function Queue({ campaign }: { campaign: Campaign }) {
  const client = useQueryClient();
  const next = useQuery({ queryKey: keys.next(campaign.id), queryFn: () => fetchNext(campaign.id) });
  const [answered, setAnswered] = useState<Item | null>(null);
  // The item just left: while the next one loads, the query still holds it,
  // and showing it again would offer a second answer to a finished item.
  const [left, setLeft] = useState<number | null>(null);
  const give = useMutation({
    mutationFn: ({ item, label }: { item: Item; label: 0 | 1 }) => answer(campaign.id, item.id, label),
    onSuccess: (item) => {
      setAnswered(item);
      void client.invalidateQueries({ queryKey: keys.campaign(campaign.id) });
    },
  });
  const mine = campaign.progress[0];
  const goOn = () => {
    setLeft(answered?.id ?? null);
    setAnswered(null);
    void client.invalidateQueries({ queryKey: keys.next(campaign.id) });
  };
  const fresh = next.data && next.data.id !== left ? next.data : null;
  return (
    <section className="panel" aria-label="Your queue">
      <h2>Your queue</h2>
      {mine && (
        <label className="coverage" aria-label="Your progress">
          {mine.answered} of {mine.assigned} answered
          <progress max={Math.max(mine.assigned, 1)} value={mine.answered} />
        </label>
      )}
      {give.error && <p role="alert" className="error">{give.error.message}</p>}
      {answered ? (
        <>
          <ItemView datasetId={campaign.dataset_id} item={answered} verb="Change answer" busy={give.isPending} onChoose={(label) => give.mutate({ item: answered, label })} />
          <button type="button" className="primary" onClick={goOn}>
            Next item
          </button>
        </>
      ) : fresh ? (
        <ItemView datasetId={campaign.dataset_id} item={fresh} verb="Answer" busy={give.isPending} onChoose={(label) => give.mutate({ item: fresh, label })} />
      ) : next.isSuccess && !next.isFetching ? (
        <p aria-label="Queue done">Your queue is done.</p>
      ) : (
        <p aria-busy="true">Next item…</p>
      )}
    </section>
  );
}

function Review({ campaign }: { campaign: Campaign }) {
  const client = useQueryClient();
  const review = useQuery({ queryKey: keys.review(campaign.id), queryFn: () => fetchReview(campaign.id) });
  const [open, setOpen] = useState<number | null>(null);
  const decide = useMutation({
    mutationFn: ({ item, label }: { item: Item; label: 0 | 1 }) => resolve(campaign.id, item.id, label),
    onSuccess: () => {
      void client.invalidateQueries({ queryKey: keys.review(campaign.id) });
      void client.invalidateQueries({ queryKey: keys.agreement(campaign.id) });
      void client.invalidateQueries({ queryKey: keys.campaign(campaign.id) });
      setOpen(null);
    },
  });
  const items = review.data ?? [];
  return (
    <section className="panel" aria-label="Review">
      <h2>Review ({items.length} disagreements)</h2>
      {items.length === 0 && <p>Nothing to review.</p>}
      <ul className="review">
        {items.map((item) => (
          <li key={item.id}>
            Trajectory {item.trajectory} [{item.t0}, {item.t1}):{" "}
            {(item.others ?? []).map((a) => `${a.labeler} ${a.label === 1 ? "optimal" : "sub-optimal"}`).join(", ")}{" "}
            <button type="button" onClick={() => setOpen(open === item.id ? null : item.id)}>
              {open === item.id ? "Close" : "Review"}
            </button>
            {open === item.id && (
              <ItemView datasetId={campaign.dataset_id} item={item} verb="Resolve" busy={decide.isPending} onChoose={(label) => decide.mutate({ item, label })} />
            )}
          </li>
        ))}
      </ul>
      {decide.error && <p role="alert" className="error">{decide.error.message}</p>}
    </section>
  );
}

function Researcher({ campaign }: { campaign: Campaign }) {
  const client = useQueryClient();
  const agreement = useQuery({ queryKey: keys.agreement(campaign.id), queryFn: () => fetchAgreement(campaign.id) });
  const [format, setFormat] = useState<FileFormat>("json");
  const frozen = useMutation({
    mutationFn: () => freeze(campaign.id),
    onSuccess: () => {
      void client.invalidateQueries({ queryKey: ["campaigns"] });
      void client.invalidateQueries({ queryKey: keys.campaign(campaign.id) });
      void client.invalidateQueries({ queryKey: ["label-sets", campaign.dataset_id] });
    },
  });
  return (
    <>
      <section className="panel" aria-label="Labelers' progress">
        <h2>Progress</h2>
        <ul>
          {campaign.progress.map((p) => (
            <li key={p.labeler}>
              {p.labeler}: {p.answered} of {p.assigned} answered
            </li>
          ))}
        </ul>
        <p aria-label="Item status">
          {Object.entries(campaign.status).map(([k, v]) => `${v} ${k}`).join(" · ")}
        </p>
        <div className="toolbar">
          {campaign.frozen_at ? (
            <p aria-label="Frozen">
              Frozen into label set{" "}
              <Link to={`/labeling?dataset=${campaign.dataset_id}&set=${campaign.label_set_id}`}>#{campaign.label_set_id}</Link>
            </p>
          ) : (
            <button type="button" className="primary" disabled={frozen.isPending} onClick={() => frozen.mutate()}>
              Freeze into a label set
            </button>
          )}
          <label>
            Export format
            <select value={format} onChange={(e) => setFormat(e.target.value as FileFormat)}>
              {FORMATS.map((f) => (
                <option key={f.value} value={f.value}>
                  {f.label}
                </option>
              ))}
            </select>
          </label>
          <a href={campaignExportUrl(campaign.id, format)} download>
            Export campaign
          </a>
        </div>
        {frozen.error && <p role="alert" className="error">{frozen.error.message}</p>}
      </section>
      {agreement.data && <AgreementPanel agreement={agreement.data} />}
      {agreement.error && <p role="alert" className="error">{agreement.error.message}</p>}
      {!campaign.frozen_at && <Review campaign={campaign} />}
    </>
  );
}

function Files({ datasetId }: { datasetId: number }) {
  const client = useQueryClient();
  const sets = useQuery({ queryKey: ["label-sets", datasetId], queryFn: () => fetchSets(datasetId) });
  const [setId, setSetId] = useState<number | null>(null);
  const [format, setFormat] = useState<FileFormat>("json");
  const [kind, setKind] = useState<"label set" | "campaign">("label set");
  const [name, setName] = useState("imported");
  const [file, setFile] = useState<File | null>(null);
  const upload = useMutation({
    mutationFn: () => importFile(kind, { file: file as File, datasetId, name, format }),
    onSuccess: () => {
      void client.invalidateQueries({ queryKey: ["label-sets", datasetId] });
      void client.invalidateQueries({ queryKey: ["campaigns"] });
    },
  });
  const chosen = setId ?? sets.data?.at(-1)?.id ?? null;
  return (
    <section className="panel" aria-label="Files">
      <h2>Export and import</h2>
      <div className="toolbar">
        <label>
          Format
          <select value={format} onChange={(e) => setFormat(e.target.value as FileFormat)}>
            {FORMATS.map((f) => (
              <option key={f.value} value={f.value}>
                {f.label}
              </option>
            ))}
          </select>
        </label>
        {sets.data && sets.data.length > 0 && (
          <>
            <label>
              Label set
              <select value={chosen ?? ""} onChange={(e) => setSetId(Number(e.target.value))}>
                {sets.data.map((s) => (
                  <option key={s.id} value={s.id}>
                    {s.name} v{s.version}
                  </option>
                ))}
              </select>
            </label>
            {chosen !== null && (
              <a href={labelSetExportUrl(chosen, format)} download>
                Export label set
              </a>
            )}
          </>
        )}
      </div>
      <form
        className="toolbar"
        aria-label="Import"
        onSubmit={(e) => {
          e.preventDefault();
          upload.mutate();
        }}
      >
        <label>
          Import as
          <select value={kind} onChange={(e) => setKind(e.target.value as "label set" | "campaign")}>
            <option value="label set">label set</option>
            <option value="campaign">campaign</option>
          </select>
        </label>
        <label>
          Name
          <input value={name} onChange={(e) => setName(e.target.value)} required maxLength={200} />
        </label>
        <label>
          File
          <input type="file" accept=".json,.csv" onChange={(e) => setFile(e.target.files?.[0] ?? null)} />
        </label>
        <button type="submit" disabled={!file || upload.isPending}>
          Import
        </button>
        {upload.data && <span role="status">Imported {kind} #{upload.data.id}</span>}
        {upload.error && (
          <span role="alert" className="error">
            {upload.error.message}
          </span>
        )}
      </form>
    </section>
  );
}

export function CampaignsPage() {
  const { user, role } = useAuth();
  const researcher = role === "admin" || role === "researcher";
  const [params, setParams] = useSearchParams();
  const datasetId = numberOf(params.get("dataset"));
  const campaignId = numberOf(params.get("campaign"));
  const choose = (changes: Record<string, number | null>) => {
    const next = new URLSearchParams(params);
    for (const [key, value] of Object.entries(changes)) {
      if (value === null) next.delete(key);
      else next.set(key, String(value));
    }
    setParams(next, { replace: true });
  };
  const datasets = useQuery({
    queryKey: ["datasets"],
    queryFn: () => unwrap(api.GET("/api/v1/datasets", { params: { query: { limit: 500 } } })),
  });
  const campaigns = useQuery({ queryKey: keys.campaigns(datasetId), queryFn: () => fetchCampaigns(datasetId) });
  const campaign = useQuery({
    queryKey: keys.campaign(campaignId ?? -1),
    queryFn: () => fetchCampaign(campaignId as number),
    enabled: campaignId !== null,
  });
  const c = campaign.data;
  const labeling = c !== undefined && user !== null && c.labelers.includes(user.email) && !c.frozen_at;
  return (
    <div className="campaigns-page">
      <h1>Campaigns</h1>
      <div className="toolbar">
        <label>
          Dataset
          <select value={datasetId ?? ""} onChange={(e) => choose({ dataset: numberOf(e.target.value), campaign: null })}>
            <option value="">every dataset</option>
            {datasets.data?.data.map((d) => (
              <option key={d.id} value={d.id}>
                {d.name} ({d.env_id})
              </option>
            ))}
          </select>
        </label>
        <label>
          Campaign
          <select value={campaignId ?? ""} onChange={(e) => choose({ campaign: numberOf(e.target.value) })}>
            <option value="">choose a campaign</option>
            {campaigns.data?.map((x) => (
              <option key={x.id} value={x.id}>
                {x.name} ({x.items} items{x.frozen_at ? ", frozen" : ""})
              </option>
            ))}
          </select>
        </label>
      </div>
      {campaigns.error && <p role="alert" className="error">{campaigns.error.message}</p>}
      {researcher && datasetId !== null && campaignId === null && (
        <NewCampaign datasetId={datasetId} onMade={(made) => choose({ campaign: made.id })} />
      )}
      {c && (
        <p className="muted" aria-label="Campaign rule">
          {c.items} items · {c.segment_length}-step segments · overlap {Math.round(100 * c.overlap)} % to {c.raters} labelers ·
          rule: {c.rule} · {c.use_suggestion ? "queues follow the suggestion" : "queues in plan order"}
        </p>
      )}
      {c && labeling && <Queue key={c.id} campaign={c} />}
      {c && researcher && <Researcher campaign={c} />}
      {researcher && datasetId !== null && <Files datasetId={datasetId} />}
    </div>
  );
}

/**
 * Labeling one trajectory: the per-step chart and the 3D replay in step (one
 * frame slider, one play/pause), brushing and the keyboard (see `keys.ts`),
 * the segment list, undo/redo.
 */
import { useQuery } from "@tanstack/react-query";
import { useEffect, useMemo, useRef, useState } from "react";
import { api, unwrap } from "../../api/client";
import { useAuth } from "../../auth";
import { SeriesPicker } from "../../components/SeriesPicker";
import { StepChart } from "../../components/StepChart";
import { defaultSeries, pickSeries, seriesOptions } from "../../components/trajectorySeries";
import type { Segment } from "./api";
import { belongsToControl, commandOf, type Command } from "./keys";
import { SegmentList, rangeText } from "./SegmentList";
import { brushToSpan } from "./segments";
import { LinkedReplay } from "./LinkedReplay";
import { useLabeling } from "./useLabeling";
import { usePlayback } from "./usePlayback";

type Props = {
  datasetId: number;
  setId: number;
  editable: boolean;
  trajectory: number;
  length: number;
  segments: Segment[];
};

export function Workbench({ datasetId, setId, editable, trajectory, length, segments }: Props) {
  const { user, role } = useAuth();
  const arrays = useQuery({
    queryKey: ["trajectory-arrays", datasetId, trajectory],
    queryFn: () =>
      unwrap(
        api.GET("/api/v1/datasets/{dataset_id}/trajectories/{index}", {
          params: { path: { dataset_id: datasetId, index: trajectory }, query: { max_points: 5000 } },
        }),
      ),
  });
  const [picked, setPicked] = useState<string[] | null>(null);
  const session = useLabeling(setId, segments, trajectory, length);
  const playback = usePlayback(length);
  const canChange = (s: Segment) =>
    editable && (role !== "labeler" || (user !== null && s.author === user.email));

  const options = useMemo(() => (arrays.data ? seriesOptions(arrays.data) : []), [arrays.data]);
  const shown = picked ?? (arrays.data ? defaultSeries(arrays.data) : []);
  const shownKey = shown.join(",");
  const series = useMemo(
    () => (arrays.data ? pickSeries(arrays.data, shownKey.split(",")) : []),
    [arrays.data, shownKey],
  );
  const bands = useMemo(
    () =>
      session.segments.map((s) => ({ t0: s.t0, t1: s.t1, label: s.label, selected: s.id === session.selected?.id })),
    [session.segments, session.selected],
  );

  const run = (command: Command) => {
    switch (command.kind) {
      case "label":
        if (editable) session.label(command.value);
        break;
      case "move":
      case "resize":
        if (editable && session.selected && canChange(session.selected)) session.nudge(command.kind, command.delta);
        break;
      case "step":
        playback.seek(playback.frame + command.delta);
        break;
      case "markStart": {
        const end = session.pending && session.pending.t1 > playback.frame ? session.pending.t1 : playback.frame + 1;
        session.setPending({ t0: playback.frame, t1: end });
        break;
      }
      case "markEnd": {
        const start = session.pending && session.pending.t0 <= playback.frame ? session.pending.t0 : playback.frame;
        session.setPending({ t0: start, t1: playback.frame + 1 });
        break;
      }
      case "play":
        playback.toggle();
        break;
      case "undo":
        session.undo();
        break;
      case "redo":
        session.redo();
        break;
      case "delete":
        if (session.selected && canChange(session.selected)) session.remove(session.selected.id);
        break;
      case "escape":
        session.setPending(null);
        session.select(null);
        break;
    }
  };
  const runRef = useRef(run);
  runRef.current = run;
  const hasSelection = session.selected !== null;

  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      if (belongsToControl(e.target, e.key)) return;
      const command = commandOf(e, hasSelection);
      if (!command) return;
      e.preventDefault();
      runRef.current(command);
    };
    window.addEventListener("keydown", onKey);
    return () => window.removeEventListener("keydown", onKey);
  }, [hasSelection]);

  const onBrush = (from: number, to: number) => {
    const span = brushToSpan(from, to, length);
    session.setPending(span);
    session.select(null);
  };
  const onSeek = (step: number) => {
    playback.seek(step);
    const hit = session.segments.find((s) => s.t0 <= step && step < s.t1);
    session.select(hit?.id ?? null);
  };

  return (
    <div className="workbench">
      <div className="workbench-views">
        <div className="workbench-chart">
          {arrays.error && <p role="alert" className="error">{(arrays.error as Error).message}</p>}
          {arrays.data && (
            <>
              <StepChart
                name={`Trajectory ${trajectory} per step`}
                steps={arrays.data.steps}
                series={series}
                cursor={playback.frame}
                bands={bands}
                pending={session.pending}
                onSeek={onSeek}
                onBrush={editable ? onBrush : undefined}
              />
              <SeriesPicker options={options} picked={shown} onChange={setPicked} name="Chart series" />
            </>
          )}
        </div>
        <LinkedReplay dataset={datasetId} trajectory={trajectory} onViewer={playback.setViewer} />
      </div>
      <div className="toolbar playback">
        <button type="button" onClick={playback.toggle} aria-label={playback.playing ? "Pause" : "Play"}>
          {playback.playing ? "Pause" : "Play"}
        </button>
        <label>
          Step
          <input
            type="range"
            min={0}
            max={Math.max(length - 1, 0)}
            value={playback.frame}
            onChange={(e) => playback.seek(e.target.valueAsNumber)}
            aria-label="Step"
          />
        </label>
        <output aria-label="Current step">
          {playback.frame} / {length - 1}
        </output>
        <span className="muted">{playback.linked ? "3D view in step" : "3D view not linked yet: the chart plays on its own"}</span>
      </div>
      {editable && (
        <div className="toolbar labeling-actions">
          <span aria-label="Brushed range">
            {session.pending ? `Brushed ${rangeText(session.pending)}` : "Brush the chart or press [ and ] to mark a range"}
          </span>
          <button type="button" disabled={!session.pending && !session.selected} onClick={() => run({ kind: "label", value: 1 })}>
            Mark optimal (1)
          </button>
          <button type="button" disabled={!session.pending && !session.selected} onClick={() => run({ kind: "label", value: 0 })}>
            Mark sub-optimal (0)
          </button>
          <button type="button" disabled={session.history.past.length === 0} onClick={session.undo}>
            Undo
          </button>
          <button type="button" disabled={session.history.future.length === 0} onClick={session.redo}>
            Redo
          </button>
        </div>
      )}
      {session.error && (
        <p role="alert" className="error">
          {session.error}
        </p>
      )}
      <h2>Segments of trajectory {trajectory}</h2>
      <SegmentList
        segments={session.segments}
        selectedId={session.selected?.id ?? null}
        length={length}
        canChange={canChange}
        onSelect={(id) => {
          session.select(id);
          const s = session.segments.find((x) => x.id === id);
          if (s) playback.seek(s.t0);
        }}
        onEdit={session.edit}
        onDelete={session.remove}
      />
      <details className="shortcuts">
        <summary>Keyboard shortcuts</summary>
        <p>
          1 or o: optimal · 0 or s: sub-optimal · ← →: move the selected segment (or step) · Shift+← →: resize it ·
          [ ]: mark a range at the current step · Space: play/pause · Ctrl+Z / Ctrl+Shift+Z: undo/redo · Delete:
          delete the selected segment · Esc: clear
        </p>
      </details>
    </div>
  );
}

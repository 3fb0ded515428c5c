/**
 * A dataset trajectory's 3D replay (the viewer page in an iframe) with a handle
 * on the viewer's JS API (`window.viewer` of the same-origin frame, docs/replay.md),
 * so the page can keep its chart and controls in step with it. The viewer reads
 * the session cookie of this browser (same origin), so it needs no token.
 */
import { useEffect, useRef } from "react";

/** The part of `PcailReplay.Viewer` the labeling page drives. */
export type ReplayViewer = {
  frame: number;
  frames: number;
  playing: boolean;
  play(): void;
  pause(): void;
  toggle(): void;
  seek(frame: number): void;
  onFrame(cb: (e: { frame: number }) => void): () => void;
  onLoad(cb: (timeline: unknown) => void): () => void;
};

type Props = {
  dataset: number;
  trajectory: number;
  /** Called with the viewer once its page has started, and with null when it goes. */
  onViewer: (viewer: ReplayViewer | null) => void;
};

export function LinkedReplay({ dataset, trajectory, onViewer }: Props) {
  const frame = useRef<HTMLIFrameElement>(null);
  const report = useRef(onViewer);
  report.current = onViewer;

  useEffect(() => {
    const el = frame.current;
    if (!el) return;
    const attach = () => {
      const win = el.contentWindow as (Window & { viewer?: ReplayViewer }) | null;
      report.current(win?.viewer ?? null);
    };
    el.addEventListener("load", attach);
    return () => {
      el.removeEventListener("load", attach);
      report.current(null);
    };
  }, [dataset, trajectory]);

  return (
    <iframe
      ref={frame}
      className="replay"
      title={`3D replay of trajectory ${trajectory}`}
      src={`/api/v1/viewer/?dataset=${dataset}&trajectory=${trajectory}&controls=0`}
    />
  );
}

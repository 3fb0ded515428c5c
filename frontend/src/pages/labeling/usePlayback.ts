/**
 * One frame and one play/pause state shared by the chart and the 3D viewer.
 *
 * Once the embedded viewer has loaded its replay it keeps the clock: `seek`
 * and `toggle` drive it and its `onFrame` reports back (playback, its own
 * slider and keys included). Until then, or when the trajectory has no
 * replay, a local clock plays at `fps` so the chart still plays.
 */
import { useCallback, useEffect, useRef, useState } from "react";
import type { ReplayViewer } from "./LinkedReplay";

export type Playback = {
  frame: number;
  playing: boolean;
  /** Whether the 3D viewer has loaded and keeps the clock. */
  linked: boolean;
  seek: (frame: number) => void;
  toggle: () => void;
  setViewer: (viewer: ReplayViewer | null) => void;
};

export function usePlayback(frames: number, fps = 20): Playback {
  const [frame, setFrame] = useState(0);
  const [playing, setPlaying] = useState(false);
  const [viewer, setViewerState] = useState<ReplayViewer | null>(null);
  const [linked, setLinked] = useState(false);
  const frameRef = useRef(0);
  frameRef.current = frame;
  const clamp = useCallback(
    (t: number) => Math.max(0, Math.min(frames - 1, Math.round(t))),
    [frames],
  );

  const setViewer = useCallback((next: ReplayViewer | null) => {
    setViewerState(next);
    setLinked(Boolean(next && next.frames > 0));
  }, []);

  useEffect(() => {
    setFrame(0);
    setPlaying(false);
  }, [frames]);

  useEffect(() => {
    if (!viewer) return;
    const offFrame = viewer.onFrame(({ frame: shown }) => {
      setFrame(shown);
      setPlaying(viewer.playing);
    });
    const offLoad = viewer.onLoad(() => {
      // The viewer starts playing right after its load listeners: stop it after that.
      queueMicrotask(() => {
        viewer.pause();
        viewer.seek(frameRef.current);
        setPlaying(false);
        setLinked(true);
      });
    });
    return () => {
      offFrame();
      offLoad();
    };
  }, [viewer]);

  useEffect(() => {
    if (!playing || linked || frames <= 0) return;
    const timer = setInterval(() => setFrame((f) => (f + 1 >= frames ? 0 : f + 1)), 1000 / fps);
    return () => clearInterval(timer);
  }, [playing, linked, frames, fps]);

  const seek = useCallback(
    (t: number) => {
      const target = clamp(t);
      setFrame(target);
      if (viewer && linked) viewer.seek(target);
    },
    [clamp, viewer, linked],
  );

  const toggle = useCallback(() => {
    if (viewer && linked) {
      viewer.toggle();
      setPlaying(viewer.playing);
    } else {
      setPlaying((p) => !p);
    }
  }, [viewer, linked]);

  return { frame, playing, linked, seek, toggle, setViewer };
}

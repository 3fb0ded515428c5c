/**
 * The 3D view behind the boat and the 2D map, drawn every animation frame
 * from the socket's track: the pose moves from the previous step's to the
 * newest over one step period, so the boat glides between steps.
 */
import { useEffect, useRef, useState } from "react";
import type { MutableRefObject } from "react";
import { interpolatePose } from "./interpolate";
import { Lake3D } from "./lake3d";
import { drawMap } from "./map2d";
import type { EpisodeStart } from "./protocol";
import { markFrame, type Track } from "./useDriveSocket";

const MAP_SIZE = 320;

export function Viewport({
  episode,
  track,
}: {
  episode: EpisodeStart | null;
  track: MutableRefObject<Track>;
}) {
  const sceneCanvas = useRef<HTMLCanvasElement>(null);
  const mapCanvas = useRef<HTMLCanvasElement>(null);
  const lake = useRef<Lake3D | null>(null);
  const [noWebGL, setNoWebGL] = useState<string | null>(null);

  useEffect(() => {
    if (!sceneCanvas.current) return;
    try {
      lake.current = new Lake3D(sceneCanvas.current);
    } catch (exc) {
      setNoWebGL(String(exc));
    }
    return () => {
      lake.current?.dispose();
      lake.current = null;
    };
  }, []);

  useEffect(() => {
    if (!episode) return;
    lake.current?.setLayout(episode.layout, episode.success_radius);
    let frame = 0;
    const draw = (now: number) => {
      const t = track.current;
      if (t.latest) {
        const fraction = (now - t.arrivedAt) / t.periodMs;
        const pose = interpolatePose(t.prev?.pose ?? null, t.latest.pose, fraction);
        lake.current?.render(pose, t.trail);
        const ctx = mapCanvas.current?.getContext("2d");
        if (ctx) drawMap(ctx, MAP_SIZE, episode.layout, episode.success_radius, t.trail, pose);
        markFrame(t, now);
      }
      frame = requestAnimationFrame(draw);
    };
    frame = requestAnimationFrame(draw);
    return () => cancelAnimationFrame(frame);
  }, [episode, track]);

  return (
    <div className="drive-viewport">
      <canvas
        ref={sceneCanvas}
        className="drive-scene"
        role="img"
        aria-label="3D view behind the boat"
      />
      {noWebGL && (
        <p role="alert" className="error">
          The 3D view needs WebGL ({noWebGL}); the map still works.
        </p>
      )}
      <canvas
        ref={mapCanvas}
        className="drive-map"
        width={MAP_SIZE}
        height={MAP_SIZE}
        role="img"
        aria-label="Map of the lake"
      />
    </div>
  );
}

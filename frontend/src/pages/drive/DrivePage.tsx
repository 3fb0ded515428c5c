/**
 * The Drive page: pick a task and a recording dataset, then drive episodes
 * with the keyboard or a gamepad while the server simulates the boat; every
 * ended episode is stored as a trajectory of the dataset, and the operator's
 * practice curve grows below.
 */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useCallback, useEffect, useRef, useState } from "react";
import type { FormEvent } from "react";
import { api, unwrap } from "../../api/client";
import { allows, useAuth } from "../../auth";
import { Hud } from "./Hud";
import {
  combineInputs,
  DRIVE_KEYS,
  firstGamepadInput,
  keyboardInput,
  NEUTRAL,
  sameInput,
  type DriveInput,
} from "./input";
import { Practice } from "./Practice";
import { socketUrl } from "./protocol";
import { useDriveSocket } from "./useDriveSocket";
import { Viewport } from "./Viewport";
import "./drive.css";

const USV = "pcail/USVRecon-v0";

/** Keyboard and gamepad, read into one input that is sent whenever it changes. */
function useOperatorInput(
  active: boolean,
  send: (input: DriveInput, device: "keyboard" | "gamepad", at: number) => void,
) {
  const keys = useRef(new Set<string>());
  const pad = useRef<DriveInput | null>(null);
  const sent = useRef<DriveInput>(NEUTRAL);

  const update = useCallback(
    (at: number) => {
      const { input, device } = combineInputs(keyboardInput(keys.current), pad.current);
      if (sameInput(input, sent.current)) return;
      sent.current = input;
      send(input, device, at);
    },
    [send],
  );

  useEffect(() => {
    if (!active) return;
    const typing = (e: KeyboardEvent) =>
      e.target instanceof HTMLElement && e.target.closest("input, select, textarea") !== null;
    const down = (e: KeyboardEvent) => {
      if (!DRIVE_KEYS.has(e.code) || typing(e)) return;
      e.preventDefault();
      keys.current.add(e.code);
      update(e.timeStamp);
    };
    const up = (e: KeyboardEvent) => {
      if (!keys.current.delete(e.code)) return;
      e.preventDefault();
      update(e.timeStamp);
    };
    const blur = () => {
      keys.current.clear();
      update(performance.now());
    };
    let frame = 0;
    const poll = (now: number) => {
      const pads = navigator.getGamepads ? navigator.getGamepads() : [];
      pad.current = firstGamepadInput(pads);
      update(now);
      frame = requestAnimationFrame(poll);
    };
    frame = requestAnimationFrame(poll);
    window.addEventListener("keydown", down);
    window.addEventListener("keyup", up);
    window.addEventListener("blur", blur);
    return () => {
      cancelAnimationFrame(frame);
      window.removeEventListener("keydown", down);
      window.removeEventListener("keyup", up);
      window.removeEventListener("blur", blur);
    };
  }, [active, update]);
}

function NewRecordingDataset({ envId, onMade }: { envId: string; onMade: (id: number) => void }) {
  const [name, setName] = useState("");
  const make = useMutation({
    mutationFn: () =>
      unwrap(api.POST("/api/v1/drive/datasets", { body: { name, env_id: envId } })),
    onSuccess: (row) => {
      setName("");
      onMade(row.id);
    },
  });
  return (
    <form
      className="drive-row"
      onSubmit={(e: FormEvent) => {
        e.preventDefault();
        make.mutate();
      }}
    >
      <label>
        New recording dataset
        <input value={name} onChange={(e) => setName(e.target.value)} required maxLength={200} />
      </label>
      <button type="submit" disabled={!name || make.isPending}>
        Create dataset
      </button>
      {make.error && (
        <span role="alert" className="error">
          {make.error.message}
        </span>
      )}
    </form>
  );
}

export function DrivePage() {
  const { role } = useAuth();
  const queryClient = useQueryClient();
  const drive = useDriveSocket();
  const [envId, setEnvId] = useState(USV);
  const [datasetId, setDatasetId] = useState<number | null>(null);
  const [seed, setSeed] = useState("");
  const [speed, setSpeed] = useState("1");

  const tasks = useQuery({
    queryKey: ["drive-tasks"],
    queryFn: () => unwrap(api.GET("/api/v1/drive/tasks")),
  });
  const datasets = useQuery({
    queryKey: ["datasets", { env_id: envId }],
    queryFn: () =>
      unwrap(api.GET("/api/v1/datasets", { params: { query: { env_id: envId, limit: 500 } } })),
  });
  const recordable = (datasets.data?.data ?? []).filter((d) => d.source === "drive");
  const chosen = datasetId ?? recordable[0]?.id ?? null;
  const practice = useQuery({
    queryKey: ["drive-practice", envId],
    queryFn: () =>
      unwrap(api.GET("/api/v1/drive/practice", { params: { query: { env_id: envId } } })),
  });

  const open = useMutation({
    mutationFn: () =>
      unwrap(
        api.POST("/api/v1/drive/sessions", {
          body: {
            env_id: envId,
            dataset_id: chosen ?? 0,
            layout_seed: seed === "" ? null : Number(seed),
            time_scale: Number(speed),
          },
        }),
      ),
    onSuccess: (session) => drive.connect(socketUrl(session.websocket, window.location)),
  });

  const running = drive.running;
  useOperatorInput(drive.status === "open", drive.sendInput);

  const ended = drive.end;
  useEffect(() => {
    if (!ended) return;
    void queryClient.invalidateQueries({ queryKey: ["drive-practice"] });
    void queryClient.invalidateQueries({ queryKey: ["datasets"] });
  }, [ended, queryClient]);

  const connected = drive.status === "open" || drive.status === "connecting";
  return (
    <div className="drive-page">
      <h1>Drive</h1>
      <form
        className="drive-setup"
        onSubmit={(e: FormEvent) => {
          e.preventDefault();
          open.mutate();
        }}
      >
        <label>
          Task
          <select value={envId} onChange={(e) => setEnvId(e.target.value)} disabled={connected}>
            {(tasks.data ?? [{ env_id: USV }]).map((t) => (
              <option key={t.env_id} value={t.env_id}>
                {t.env_id}
              </option>
            ))}
          </select>
        </label>
        <label>
          Record into
          <select
            value={chosen ?? ""}
            onChange={(e) => setDatasetId(Number(e.target.value))}
            disabled={connected}
          >
            {recordable.length === 0 && <option value="">no recording dataset yet</option>}
            {recordable.map((d) => (
              <option key={d.id} value={d.id}>
                {d.name} ({d.n_trajectories} episodes)
              </option>
            ))}
          </select>
        </label>
        <label>
          Layout seed
          <input
            type="number"
            min={0}
            step={1}
            value={seed}
            placeholder="new lake each episode"
            onChange={(e) => setSeed(e.target.value)}
            disabled={connected}
          />
        </label>
        <label>
          Simulation speed
          <input
            type="number"
            min={0.25}
            max={20}
            step={0.25}
            value={speed}
            onChange={(e) => setSpeed(e.target.value)}
            disabled={connected}
          />
        </label>
        {connected ? (
          <button type="button" onClick={drive.disconnect}>
            Leave session
          </button>
        ) : (
          <button type="submit" className="primary" disabled={chosen === null || open.isPending}>
            Connect
          </button>
        )}
        {open.error && (
          <span role="alert" className="error">
            {open.error.message}
          </span>
        )}
      </form>
      {allows(role, "researcher") && !connected && (
        <NewRecordingDataset
          envId={envId}
          onMade={(id) => {
            setDatasetId(id);
            void queryClient.invalidateQueries({ queryKey: ["datasets"] });
          }}
        />
      )}
      {connected && (
        <section aria-label="Drive session" className="drive-session">
          <div className="drive-row">
            <button
              type="button"
              className="primary"
              onClick={drive.start}
              disabled={drive.status !== "open" || running}
            >
              {drive.episode ? "Start next episode" : "Start episode"}
            </button>
            <button type="button" onClick={drive.stop} disabled={!running}>
              Stop episode
            </button>
            <span className="muted">
              W/S or ↑/↓ throttle · A/D or ←/→ steer · gamepad: left stick throttle, right stick
              steer
            </span>
          </div>
          {drive.error && (
            <p role="alert" className="error">
              {drive.error}
            </p>
          )}
          <Viewport episode={drive.episode} track={drive.track} />
          <Hud state={drive.state} maxSteps={drive.episode?.max_steps ?? 0} end={drive.end} />
        </section>
      )}
      {drive.status === "closed" && (
        <p role="alert" className="error">
          The drive connection closed; any running episode was stored as truncated.
        </p>
      )}
      <Practice summary={practice.data} />
    </div>
  );
}

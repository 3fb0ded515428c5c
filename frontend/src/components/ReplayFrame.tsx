/**
 * The 3D replay viewer (docs/replay.md) in an iframe: a run's rollout, a
 * run's newest rollout followed live, or a dataset trajectory. The viewer
 * is on the same origin, so the session cookie signs its requests; a token
 * given explicitly goes in the URL fragment (never sent to a server).
 */

export type ReplaySource =
  | { run: number; rollout: number }
  | { run: number; live: true }
  | { dataset: number; trajectory: number };

export function viewerUrl(source: ReplaySource, token: string | null = null): string {
  const query = new URLSearchParams();
  for (const [key, value] of Object.entries(source)) query.set(key, value === true ? "1" : String(value));
  return `/api/v1/viewer/?${query}${token ? `#token=${encodeURIComponent(token)}` : ""}`;
}

export function ReplayFrame({ source, title }: { source: ReplaySource; title: string }) {
  return <iframe className="replay" title={title} src={viewerUrl(source)} />;
}

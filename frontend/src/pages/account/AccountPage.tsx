/**
 * The signed-in user's account: change the password, and create, list and
 * revoke API tokens for scripts (docs/api.md). The limits are the server's:
 * a password of at least 10 characters that is not a common one, tokens of
 * 1 to 365 days (made with the password: a token may not outlive this
 * sign-in's without it).
 */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { ConfirmButton } from "../../components/ConfirmButton";
import { useState, type FormEvent } from "react";
import { api, unwrap, type Schemas } from "../../api/client";
import { useAuth } from "../../auth";
import "./account.css";
import { formatTime } from "./time";

export const PASSWORD_MIN = 10;
export const TOKEN_DAYS_MAX = 365;

type Token = Schemas["ApiTokenPublic"];

export function tokenState(token: Token, now: Date = new Date()): string {
  if (token.revoked_at) return "revoked";
  if (new Date(token.expires_at) <= now) return "expired";
  return "active";
}

function PasswordForm() {
  const { user, refresh } = useAuth();
  const [current, setCurrent] = useState("");
  const [next, setNext] = useState("");
  const [again, setAgain] = useState("");
  const [done, setDone] = useState(false);
  const change = useMutation({
    mutationFn: () =>
      unwrap(
        api.POST("/api/v1/auth/password", {
          body: { current_password: current, new_password: next },
        }),
      ),
    onSuccess: async () => {
      setCurrent("");
      setNext("");
      setAgain("");
      setDone(true);
      await refresh();
    },
  });
  const mismatch = again !== "" && again !== next;

  function submit(event: FormEvent) {
    event.preventDefault();
    setDone(false);
    if (!mismatch) change.mutate();
  }

  return (
    <form className="panel" aria-labelledby="password-title" onSubmit={submit}>
      <h2 id="password-title">Password</h2>
      {user?.must_change_password && (
        <p role="alert" className="error">
          You signed in with a one-time password: choose your own before going on.
        </p>
      )}
      <label>
        Current password
        <input
          type="password"
          autoComplete="current-password"
          required
          value={current}
          onChange={(e) => setCurrent(e.target.value)}
        />
      </label>
      <label>
        New password
        <input
          type="password"
          autoComplete="new-password"
          required
          minLength={PASSWORD_MIN}
          maxLength={256}
          value={next}
          onChange={(e) => setNext(e.target.value)}
        />
      </label>
      <label>
        New password again
        <input
          type="password"
          autoComplete="new-password"
          required
          value={again}
          onChange={(e) => setAgain(e.target.value)}
        />
      </label>
      <p className="hint">
        At least {PASSWORD_MIN} characters; common passwords are refused. Changing it signs
        out every other session and revokes your API tokens.
      </p>
      {mismatch && <p className="error">The two new passwords differ.</p>}
      {change.error && (
        <p role="alert" className="error">
          {change.error.message}
        </p>
      )}
      {done && <p role="status">Password changed.</p>}
      <button type="submit" disabled={change.isPending || mismatch}>
        Change password
      </button>
    </form>
  );
}

type Secret = { id: number; token: string };

function TokenForm({ onMade }: { onMade: (secret: Secret) => void }) {
  const client = useQueryClient();
  const [name, setName] = useState("");
  const [days, setDays] = useState("90");
  const [password, setPassword] = useState("");
  const make = useMutation({
    mutationFn: () =>
      unwrap(
        api.POST("/api/v1/auth/tokens", {
          body: { name, expires_in_days: Number(days), current_password: password },
        }),
      ),
    onSuccess: (made) => {
      setName("");
      setPassword("");
      onMade({ id: made.id, token: made.token });
      void client.invalidateQueries({ queryKey: ["tokens"] });
    },
  });
  return (
    <form
      aria-label="New API token"
      onSubmit={(event) => {
        event.preventDefault();
        make.mutate();
      }}
    >
      <label>
        Name
        <input required maxLength={100} value={name} onChange={(e) => setName(e.target.value)} />
      </label>
      <label>
        Valid for (days)
        <input
          type="number"
          min={1}
          max={TOKEN_DAYS_MAX}
          step={1}
          required
          value={days}
          onChange={(e) => setDays(e.target.value)}
        />
      </label>
      <label>
        Your password
        <input
          type="password"
          autoComplete="current-password"
          required
          value={password}
          onChange={(e) => setPassword(e.target.value)}
        />
      </label>
      <button type="submit" disabled={make.isPending}>
        Create token
      </button>
      {make.error && (
        <p role="alert" className="error">
          {make.error.message}
        </p>
      )}
    </form>
  );
}

export function Tokens() {
  const client = useQueryClient();
  const [secret, setSecret] = useState<Secret | null>(null);
  const tokens = useQuery({
    queryKey: ["tokens"],
    queryFn: () => unwrap(api.GET("/api/v1/auth/tokens")),
  });
  const revoke = useMutation({
    mutationFn: (id: number) =>
      unwrap(api.DELETE("/api/v1/auth/tokens/{token_id}", { params: { path: { token_id: id } } })),
    onSuccess: (_, id) => {
      // a revoked token's secret is worth nothing: take it off the screen
      setSecret((shown) => (shown?.id === id ? null : shown));
      void client.invalidateQueries({ queryKey: ["tokens"] });
    },
  });
  const scripts = (tokens.data ?? []).filter((t) => t.name !== "login" && t.name !== "browser");
  return (
    <section className="panel" aria-labelledby="tokens-title">
      <h2 id="tokens-title">API tokens</h2>
      <p className="hint">
        Scripts send a token as <code>Authorization: Bearer &lt;token&gt;</code> (docs/api.md).
        Tokens last 1 to {TOKEN_DAYS_MAX} days; making one asks for your password, since it
        outlives this sign-in.
      </p>
      <TokenForm onMade={setSecret} />
      {secret && (
        <div role="status" className="secret">
          <p>Copy this token now; it is not shown again:</p>
          <code aria-label="New token">{secret.token}</code>
        </div>
      )}
      {revoke.error && (
        <p role="alert" className="error">
          {revoke.error.message}
        </p>
      )}
      <table aria-label="Your API tokens">
        <thead>
          <tr>
            <th>Name</th>
            <th>Starts with</th>
            <th>Created</th>
            <th>Expires</th>
            <th>State</th>
            <th />
          </tr>
        </thead>
        <tbody>
          {scripts.map((t) => (
            <tr key={t.id}>
              <td>{t.name}</td>
              <td>
                <code>{t.prefix}…</code>
              </td>
              <td>{formatTime(t.created_at)}</td>
              <td>{formatTime(t.expires_at)}</td>
              <td>{tokenState(t)}</td>
              <td>
                {tokenState(t) === "active" && (
                  <ConfirmButton
                    label={`Revoke ${t.name}`}
                    confirmLabel={`Confirm revoke ${t.name}`}
                    onConfirm={() => revoke.mutate(t.id)}
                  />
                )}
              </td>
            </tr>
          ))}
          {scripts.length === 0 && (
            <tr>
              <td colSpan={6}>No API tokens yet.</td>
            </tr>
          )}
        </tbody>
      </table>
    </section>
  );
}

export function AccountPage() {
  const { user } = useAuth();
  return (
    <div className="account">
      <h1>Account</h1>
      <p>
        {user?.email} <span className="role">{user?.role}</span>
      </p>
      <PasswordForm />
      {!user?.must_change_password && <Tokens />}
    </div>
  );
}

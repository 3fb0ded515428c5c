/**
 * The second step of signing in when the password was set by an admin (or is
 * the first admin's one-time password): the server refuses everything else
 * until it is replaced, so the sign-in page asks for a new one at once.
 */
import { useState, type FormEvent } from "react";
import { api, unwrap } from "../../api/client";
import { useAuth } from "../../auth";
import { PASSWORD_MIN } from "../account/AccountPage";

export function NewPasswordForm({ typed }: { typed: string }) {
  const { user, refresh } = useAuth();
  const [current, setCurrent] = useState(typed);
  const [next, setNext] = useState("");
  const [again, setAgain] = useState("");
  const [error, setError] = useState<string | null>(null);
  const [busy, setBusy] = useState(false);
  const mismatch = again !== "" && again !== next;

  async function submit(event: FormEvent) {
    event.preventDefault();
    setBusy(true);
    setError(null);
    try {
      await unwrap(
        api.POST("/api/v1/auth/password", {
          body: { current_password: current, new_password: next },
        }),
      );
      await refresh();
    } catch (exc) {
      setError((exc as Error).message);
    } finally {
      setBusy(false);
    }
  }

  return (
    <form onSubmit={submit} aria-labelledby="new-password-title">
      <h1 id="new-password-title">Choose a new password</h1>
      <p className="hint">
        {user?.email}: your password was set for you; replace it before you go on (at least{" "}
        {PASSWORD_MIN} characters, not a common one).
      </p>
      {!typed && (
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
      )}
      <label>
        New password
        <input
          type="password"
          autoComplete="new-password"
          minLength={PASSWORD_MIN}
          required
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
      {mismatch && (
        <p role="alert" className="error">
          The two new passwords differ.
        </p>
      )}
      {error && (
        <p role="alert" className="error">
          {error}
        </p>
      )}
      <button type="submit" disabled={busy || mismatch}>
        Set password
      </button>
    </form>
  );
}

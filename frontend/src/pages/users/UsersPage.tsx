/**
 * Users (admins only): add a user with a role and a first password, change a
 * role, reset a password, deactivate or reactivate, through /api/v1/users. A
 * password an admin sets must be changed by its user at their next sign-in;
 * deactivating and resetting end the user's sessions, so both ask first.
 */
import { useMutation, useQuery, useQueryClient } from "@tanstack/react-query";
import { useState, type FormEvent } from "react";
import { api, unwrap, type Role, type Schemas, type UserPublic } from "../../api/client";
import { useAuth } from "../../auth";
import { ConfirmButton } from "../../components/ConfirmButton";
import { PASSWORD_MIN } from "../account/AccountPage";
import "./users.css";

const ROLES: Role[] = ["labeler", "researcher", "admin"];
export const ROLE_DOC: Record<Role, string> = {
  labeler: "labels demonstrations and sees runs and their scores, not the demonstrations' returns",
  researcher: "launches and compares runs",
  admin: "everything, and manages users",
};

type Change = Schemas["UserUpdate"];

function NewUserForm() {
  const client = useQueryClient();
  const [email, setEmail] = useState("");
  const [fullName, setFullName] = useState("");
  const [role, setRole] = useState<Role>("researcher");
  const [password, setPassword] = useState("");
  const [made, setMade] = useState<string | null>(null);
  const create = useMutation({
    mutationFn: () =>
      unwrap(api.POST("/api/v1/users", { body: { email, full_name: fullName, role, password, must_change_password: true } })),
    onSuccess: (user) => {
      setMade(user.email);
      setEmail("");
      setFullName("");
      setPassword("");
      void client.invalidateQueries({ queryKey: ["users"] });
    },
  });
  function submit(event: FormEvent) {
    event.preventDefault();
    setMade(null);
    create.mutate();
  }
  return (
    <form className="panel" aria-labelledby="new-user-title" onSubmit={submit}>
      <h2 id="new-user-title">Add a user</h2>
      <div className="toolbar">
        <label>
          Email
          <input type="email" required value={email} onChange={(e) => setEmail(e.target.value)} />
        </label>
        <label>
          Name
          <input maxLength={255} value={fullName} onChange={(e) => setFullName(e.target.value)} />
        </label>
        <label>
          Role
          <select value={role} onChange={(e) => setRole(e.target.value as Role)}>
            {ROLES.map((r) => (
              <option key={r} value={r}>
                {r}: {ROLE_DOC[r]}
              </option>
            ))}
          </select>
        </label>
        <label>
          First password
          <input
            type="password"
            autoComplete="new-password"
            required
            minLength={PASSWORD_MIN}
            value={password}
            onChange={(e) => setPassword(e.target.value)}
          />
        </label>
        <button type="submit" className="primary" disabled={create.isPending}>
          Add user
        </button>
      </div>
      <p className="muted">
        At least {PASSWORD_MIN} characters, not a common password. Give it to them yourself: at their first
        sign-in they must replace it with their own.
      </p>
      {create.error && (
        <p role="alert" className="error">
          {create.error.message}
        </p>
      )}
      {made && <p role="status">Added {made}; they choose their own password at first sign-in.</p>}
    </form>
  );
}

function PasswordReset({ user, onSet }: { user: UserPublic; onSet: (change: Change) => void }) {
  const [open, setOpen] = useState(false);
  const [password, setPassword] = useState("");
  if (!open) {
    return (
      <button type="button" onClick={() => setOpen(true)} aria-label={`Reset the password of ${user.email}`}>
        Reset password
      </button>
    );
  }
  const valid = password.length >= PASSWORD_MIN;
  return (
    <span className="confirm">
      <input
        type="password"
        autoComplete="new-password"
        aria-label={`New password for ${user.email}`}
        placeholder={`${PASSWORD_MIN}+ characters`}
        minLength={PASSWORD_MIN}
        value={password}
        onChange={(e) => setPassword(e.target.value)}
      />
      <ConfirmButton
        label="Set password"
        confirmLabel={`Confirm new password for ${user.email}`}
        disabled={!valid}
        onConfirm={() => {
          onSet({ password });
          setOpen(false);
          setPassword("");
        }}
      />
      <button type="button" onClick={() => setOpen(false)}>
        Close
      </button>
    </span>
  );
}

function UserRow({ user, self, onChange, busy }: { user: UserPublic; self: boolean; onChange: (change: Change) => void; busy: boolean }) {
  const state = !user.is_active ? "deactivated" : user.must_change_password ? "must change password" : "active";
  return (
    <tr data-user-id={user.id}>
      <td className="clip" title={user.full_name ? `${user.email} (${user.full_name})` : user.email}>
        {user.email}
        {(user.full_name || self) && (
          <div className="muted">
            {user.full_name}
            {self && " (you)"}
          </div>
        )}
      </td>
      <td>
        <select
          aria-label={`Role of ${user.email}`}
          value={user.role}
          disabled={busy || self}
          title={self ? "An admin cannot demote themselves" : undefined}
          onChange={(e) => onChange({ role: e.target.value as Role })}
        >
          {ROLES.map((r) => (
            <option key={r}>{r}</option>
          ))}
        </select>
      </td>
      <td>{state}</td>
      <td>{new Date(user.created_at).toLocaleDateString()}</td>
      <td className="actions">
        <PasswordReset user={user} onSet={onChange} />
        {user.is_active ? (
          !self && (
            <ConfirmButton
              label="Deactivate"
              ariaLabel={`Deactivate ${user.email}`}
              confirmLabel={`Confirm deactivate ${user.email}`}
              disabled={busy}
              onConfirm={() => onChange({ is_active: false })}
            />
          )
        ) : (
          <button type="button" disabled={busy} onClick={() => onChange({ is_active: true })} aria-label={`Reactivate ${user.email}`}>
            Reactivate
          </button>
        )}
      </td>
    </tr>
  );
}

/** The users, each with its controls; `onChange` sends one change of one user. */
export function UsersTable({ users, selfId, busyId, onChange }: {
  users: UserPublic[];
  selfId: number | undefined;
  busyId: number | undefined;
  onChange: (user: UserPublic, change: Change) => void;
}) {
  return (
    <div className="table-scroll">
      <table className="grid users" aria-label="Users">
        <thead>
          <tr>
            <th>User</th>
            <th>Role</th>
            <th>State</th>
            <th>Added</th>
            <th>Actions</th>
          </tr>
        </thead>
        <tbody>
          {users.map((u) => (
            <UserRow key={u.id} user={u} self={u.id === selfId} busy={u.id === busyId} onChange={(change) => onChange(u, change)} />
          ))}
        </tbody>
      </table>
    </div>
  );
}

const PAGE = 100;

export function UsersPage() {
  const client = useQueryClient();
  const { user: me } = useAuth();
  const [page, setPage] = useState(0);
  const [note, setNote] = useState<string | null>(null);
  const users = useQuery({
    queryKey: ["users", page],
    queryFn: () => unwrap(api.GET("/api/v1/users", { params: { query: { offset: page * PAGE, limit: PAGE } } })),
  });
  const update = useMutation({
    mutationFn: ({ user, change }: { user: UserPublic; change: Change }) =>
      unwrap(api.PATCH("/api/v1/users/{user_id}", { params: { path: { user_id: user.id } }, body: change })),
    onSuccess: (user, { change }) => {
      if (change.password) setNote(`New password set for ${user.email}: they must change it at their next sign-in; their sessions ended.`);
      else if (change.is_active === false) setNote(`${user.email} is deactivated: they cannot sign in and their sessions ended.`);
      else if (change.is_active) setNote(`${user.email} may sign in again.`);
      else if (change.role) setNote(`${user.email} is now ${user.role}.`);
      void client.invalidateQueries({ queryKey: ["users"] });
    },
  });
  const count = users.data?.count ?? 0;
  const pages = Math.max(1, Math.ceil(count / PAGE));
  return (
    <section aria-labelledby="users-title">
      <h1 id="users-title">Users</h1>
      <NewUserForm />
      {users.error && (
        <p role="alert" className="error">
          {users.error.message}
        </p>
      )}
      {update.error && (
        <p role="alert" className="error">
          {update.error.message}
        </p>
      )}
      {note && !update.error && <p role="status">{note}</p>}
      <UsersTable
        users={users.data?.data ?? []}
        selfId={me?.id}
        busyId={update.isPending ? update.variables?.user.id : undefined}
        onChange={(user, change) => {
          setNote(null);
          update.mutate({ user, change });
        }}
      />
      {pages > 1 && (
        <nav className="pager" aria-label="Pages">
          <button type="button" disabled={page === 0} onClick={() => setPage(page - 1)}>
            Previous page
          </button>
          <span>
            Page {page + 1} of {pages} · {count} users
          </span>
          <button type="button" disabled={page + 1 >= pages} onClick={() => setPage(page + 1)}>
            Next page
          </button>
        </nav>
      )}
    </section>
  );
}

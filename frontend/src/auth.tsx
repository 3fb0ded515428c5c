/**
 * The signed-in session: who it is, their role, and signing in and out.
 *
 * The session token is in an HttpOnly, SameSite cookie that the service sets
 * at sign-in (`POST /api/v1/auth/session`): every tab and reload of this
 * browser shares it for its lifetime, and no script can read it. Signing out
 * (`DELETE /api/v1/auth/session`) revokes it on the server and tells the
 * other tabs (a BroadcastChannel), which sign out too.
 */
import { useQueryClient } from "@tanstack/react-query";
import { createContext, useCallback, useContext, useEffect, useMemo, useState } from "react";
import type { ReactNode } from "react";
import {
  api,
  setUnauthorizedHandler,
  toApiError,
  unwrap,
  writeHeaders,
  type Role,
  type UserPublic,
} from "./api/client";

export type AuthState = {
  user: UserPublic | null;
  role: Role | null;
  /** True while the session cookie is being checked at start-up. */
  loading: boolean;
  signIn: (email: string, password: string) => Promise<void>;
  signOut: () => Promise<void>;
  /** Re-read the user (after a password change clears `must_change_password`). */
  refresh: () => Promise<void>;
};

const AuthContext = createContext<AuthState | null>(null);
const CHANNEL = "pcail.auth";

/** Whether `role` may do what `needed` may (admin > researcher > labeler). */
export function allows(role: Role | null, needed: Role): boolean {
  const rank: Record<Role, number> = { labeler: 0, researcher: 1, admin: 2 };
  return role !== null && rank[role] >= rank[needed];
}

function channel(): BroadcastChannel | null {
  return typeof BroadcastChannel === "undefined" ? null : new BroadcastChannel(CHANNEL);
}

export function AuthProvider({ children }: { children: ReactNode }) {
  const queryClient = useQueryClient();
  const [user, setUser] = useState<UserPublic | null>(null);
  const [loading, setLoading] = useState(true);

  const forget = useCallback(() => {
    setUser(null);
    queryClient.clear();
  }, [queryClient]);

  const refresh = useCallback(async () => {
    try {
      setUser(await unwrap(api.GET("/api/v1/auth/me")));
    } catch {
      forget();
    }
  }, [forget]);

  useEffect(() => setUnauthorizedHandler(forget), [forget]);

  useEffect(() => {
    let live = true;
    unwrap(api.GET("/api/v1/auth/me"))
      .then((me) => live && setUser(me))
      .catch(() => live && setUser(null))
      .finally(() => live && setLoading(false));
    return () => {
      live = false;
    };
  }, []);

  useEffect(() => {
    const tabs = channel();
    if (!tabs) return;
    tabs.onmessage = (event) => {
      if (event.data === "signed-out") forget();
      if (event.data === "signed-in") void refresh();
    };
    return () => tabs.close();
  }, [forget, refresh]);

  const signIn = useCallback(async (email: string, password: string) => {
    const body = new URLSearchParams({ username: email, password });
    const response = await fetch("/api/v1/auth/session", { method: "POST", body });
    const payload: unknown = await response.json().catch(() => null);
    if (!response.ok) throw toApiError(response.status, payload);
    setUser((payload as { user: UserPublic }).user);
    setLoading(false);
    channel()?.postMessage("signed-in");
  }, []);

  const signOut = useCallback(async () => {
    await fetch("/api/v1/auth/session", { method: "DELETE", headers: writeHeaders() }).catch(
      () => null,
    );
    forget();
    channel()?.postMessage("signed-out");
  }, [forget]);

  const value = useMemo<AuthState>(
    () => ({
      user,
      role: (user?.role as Role | undefined) ?? null,
      loading,
      signIn,
      signOut,
      refresh,
    }),
    [user, loading, signIn, signOut, refresh],
  );
  return <AuthContext.Provider value={value}>{children}</AuthContext.Provider>;
}

export function useAuth(): AuthState {
  const state = useContext(AuthContext);
  if (!state) throw new Error("useAuth needs an <AuthProvider> above it");
  return state;
}

/**
 * The signed-in session: who it is, their role, and signing in and out.
 * The token lives in sessionStorage (`pcail.token`), so a reload keeps the
 * session and the embedded replay viewer can use it.
 */
import { useQueryClient } from "@tanstack/react-query";
import { createContext, useCallback, useContext, useEffect, useMemo, useState } from "react";
import type { ReactNode } from "react";
import {
  api,
  getToken,
  setToken,
  setUnauthorizedHandler,
  toApiError,
  unwrap,
  type Role,
  type UserPublic,
} from "./api/client";

export type AuthState = {
  user: UserPublic | null;
  role: Role | null;
  token: string | null;
  /** True while a stored token is being checked at start-up. */
  loading: boolean;
  signIn: (email: string, password: string) => Promise<void>;
  signOut: () => void;
};

const AuthContext = createContext<AuthState | null>(null);

/** Whether `role` may do what `needed` may (admin > researcher > labeler). */
export function allows(role: Role | null, needed: Role): boolean {
  const rank: Record<Role, number> = { labeler: 0, researcher: 1, admin: 2 };
  return role !== null && rank[role] >= rank[needed];
}

export function AuthProvider({ children }: { children: ReactNode }) {
  const queryClient = useQueryClient();
  const [token, setTokenState] = useState<string | null>(() => getToken());
  const [user, setUser] = useState<UserPublic | null>(null);
  const [loading, setLoading] = useState<boolean>(() => getToken() !== null);

  const signOut = useCallback(() => {
    setToken(null);
    setTokenState(null);
    setUser(null);
    queryClient.clear();
  }, [queryClient]);

  useEffect(() => setUnauthorizedHandler(signOut), [signOut]);

  useEffect(() => {
    if (!token || user) return;
    let live = true;
    unwrap(api.GET("/api/v1/auth/me"))
      .then((me) => live && setUser(me))
      .catch(() => live && signOut())
      .finally(() => live && setLoading(false));
    return () => {
      live = false;
    };
  }, [token, user, signOut]);

  const signIn = useCallback(async (email: string, password: string) => {
    const body = new URLSearchParams({ username: email, password });
    const response = await fetch("/api/v1/auth/login", { method: "POST", body });
    const payload: unknown = await response.json().catch(() => null);
    if (!response.ok) throw toApiError(response.status, payload);
    setToken((payload as { access_token: string }).access_token);
    const me = await unwrap(api.GET("/api/v1/auth/me"));
    setUser(me);
    setTokenState(getToken());
    setLoading(false);
  }, []);

  const value = useMemo<AuthState>(
    () => ({
      user,
      role: (user?.role as Role | undefined) ?? null,
      token,
      loading,
      signIn,
      signOut,
    }),
    [user, token, loading, signIn, signOut],
  );
  return <AuthContext.Provider value={value}>{children}</AuthContext.Provider>;
}

export function useAuth(): AuthState {
  const state = useContext(AuthContext);
  if (!state) throw new Error("useAuth needs an <AuthProvider> above it");
  return state;
}

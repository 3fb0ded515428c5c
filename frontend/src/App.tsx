/** Providers and the router: sign-in, then the registry's pages inside the layout. */
import { QueryClient, QueryClientProvider } from "@tanstack/react-query";
import { Suspense, type ReactNode } from "react";
import { BrowserRouter, Navigate, Route, Routes, useLocation } from "react-router-dom";
import type { Role } from "./api/client";
import { AuthProvider, useAuth } from "./auth";
import { Layout } from "./components/Layout";
import { NotFound } from "./components/NotFound";
import { SignInPage } from "./pages/signin/SignInPage";
import { routes } from "./routes";

const queryClient = new QueryClient({
  defaultOptions: { queries: { staleTime: 2000, retry: 1, refetchOnWindowFocus: false } },
});

/** Sends a signed-out visitor to sign in, and refuses a role the page is not for. */
function Guard({ roles, children }: { roles: Role[]; children: ReactNode }) {
  const { user, role, loading } = useAuth();
  const location = useLocation();
  if (loading) return <p aria-busy="true">Loading…</p>;
  if (!user) {
    const next = encodeURIComponent(location.pathname + location.search);
    return <Navigate to={`/signin?next=${next}`} replace />;
  }
  if (user.must_change_password) {
    const next = encodeURIComponent(location.pathname + location.search);
    return <Navigate to={`/signin?next=${next}`} replace />;
  }
  if (!role || !roles.includes(role)) {
    return (
      <p role="alert" className="error">
        This page is not available to the {role} role.
      </p>
    );
  }
  return <>{children}</>;
}

function Home() {
  const { role } = useAuth();
  const first = routes.find((r) => r.label && role && r.roles.includes(role));
  return <Navigate to={first?.path ?? "/signin"} replace />;
}

export function App() {
  return (
    <QueryClientProvider client={queryClient}>
      <AuthProvider>
        <BrowserRouter>
          <Routes>
            <Route path="/signin" element={<SignInPage />} />
            <Route
              element={
                <Guard roles={["admin", "researcher", "labeler"]}>
                  <Layout />
                </Guard>
              }
            >
              <Route index element={<Home />} />
              {routes.map((r) => (
                <Route
                  key={r.path}
                  path={r.path}
                  element={
                    <Guard roles={r.roles}>
                      <Suspense fallback={<p aria-busy="true">Loading…</p>}>{r.element}</Suspense>
                    </Guard>
                  }
                />
              ))}
              <Route path="*" element={<NotFound title="No such page" detail="The address does not match a page of the dashboard." />} />
            </Route>
          </Routes>
        </BrowserRouter>
      </AuthProvider>
    </QueryClientProvider>
  );
}

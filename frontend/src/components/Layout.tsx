/** The frame of every signed-in page: the navigation built from the registry. */
import { NavLink, Outlet } from "react-router-dom";
import { useAuth } from "../auth";
import { routes } from "../routes";

export function Layout() {
  const { user, role, signOut } = useAuth();
  const links = routes.filter((r) => r.label && role && r.roles.includes(role));
  return (
    <div className="app">
      <header className="topbar">
        <span className="brand">PCAIL</span>
        <nav aria-label="Main">
          {links.map((r) => (
            <NavLink key={r.path} to={r.path}>
              {r.label}
            </NavLink>
          ))}
        </nav>
        <a className="docs-link" href="/docs" title="The REST API's documentation (Swagger UI; ReDoc at /api/v1/redoc)">
          API docs
        </a>
        <span className="who" aria-label="Signed in as">
          {user?.email} <span className="role">{role}</span>
        </span>
        <button type="button" onClick={signOut}>
          Sign out
        </button>
      </header>
      <main>
        <Outlet />
      </main>
    </div>
  );
}

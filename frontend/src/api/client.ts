/**
 * The typed client of the run service (`/api/v1`), generated from its OpenAPI
 * schema (`npm run gen:api` writes `schema.d.ts` from `openapi.json`).
 *
 * Paths are written as the schema has them: `api.GET("/api/v1/runs", ...)`.
 * The browser is signed in by an HttpOnly session cookie (set by
 * `POST /api/v1/auth/session`), so no script ever holds the token: every
 * tab of the browser shares the session, and writes carry the session's
 * CSRF token (the `pcail_csrf` cookie) as `X-CSRF-Token`.
 */
import createClient, { type Middleware } from "openapi-fetch";
import type { components, paths } from "./schema";

export type Schemas = components["schemas"];
export type RunPublic = Schemas["RunPublic"];
/** A run as the run list gives it: no config, traceback or notes (`RunPublic` has them). */
export type RunSummary = Schemas["RunSummary"];
export type UserPublic = Schemas["UserPublic"];
export type Role = Schemas["Role"];

export const CSRF_COOKIE = "pcail_csrf";
export const CSRF_HEADER = "X-CSRF-Token";

/** The session's CSRF token, from its readable cookie ("" when signed out). */
export function csrfToken(): string {
  if (typeof document === "undefined") return "";
  for (const part of document.cookie.split(";")) {
    const [name, ...value] = part.trim().split("=");
    if (name === CSRF_COOKIE) return decodeURIComponent(value.join("="));
  }
  return "";
}

/** Headers a hand-written `fetch` write needs (the client adds them itself). */
export function writeHeaders(): Record<string, string> {
  const token = csrfToken();
  return token ? { [CSRF_HEADER]: token } : {};
}

/**
 * Always null: the session token lives in an HttpOnly cookie that scripts
 * cannot read (kept so that old callers build URLs without a token).
 */
export function getToken(): string | null {
  return null;
}

/** Called when the service answers 401 (the session expired or was ended). */
let onUnauthorized: () => void = () => {};
export function setUnauthorizedHandler(handler: () => void): void {
  onUnauthorized = handler;
}

const SAFE = new Set(["GET", "HEAD", "OPTIONS"]);

const auth: Middleware = {
  onRequest({ request }) {
    if (!SAFE.has(request.method)) {
      const token = csrfToken();
      if (token) request.headers.set(CSRF_HEADER, token);
    }
    return request;
  },
  onResponse({ request, response }) {
    if (response.status === 401 && !request.url.endsWith("/auth/me")) onUnauthorized();
    return response;
  },
};

const origin = typeof window === "undefined" ? "http://localhost" : window.location.origin;
export const api = createClient<paths>({ baseUrl: origin });
api.use(auth);

/** An error answer of the service: its message, status and the fields it names. */
export class ApiError extends Error {
  readonly status: number;
  /** Message per field (`"config.seed"`, `"params.lr"`, ...), from 422 answers. */
  readonly fields: Record<string, string>;

  constructor(status: number, message: string, fields: Record<string, string> = {}) {
    super(message);
    this.name = "ApiError";
    this.status = status;
    this.fields = fields;
  }
}

type ValidationItem = { loc?: (string | number)[]; msg?: string };

/** Turn an error body (`{detail, field}` or FastAPI's validation list) into an ApiError. */
export function toApiError(status: number, body: unknown): ApiError {
  const detail = (body as { detail?: unknown } | null)?.detail;
  const field = (body as { field?: unknown } | null)?.field;
  if (typeof detail === "string") {
    const fields = typeof field === "string" && field ? { [field]: detail } : {};
    return new ApiError(status, detail, fields);
  }
  if (Array.isArray(detail)) {
    const fields: Record<string, string> = {};
    const lines = (detail as ValidationItem[]).map((item) => {
      const loc = (item.loc ?? []).filter((p) => p !== "body" && p !== "query");
      const name = loc.join(".");
      const msg = item.msg ?? "invalid";
      if (name) fields[name] = msg;
      return name ? `${name}: ${msg}` : msg;
    });
    return new ApiError(status, lines.join("; "), fields);
  }
  if (status >= 500 || status === 0) {
    return new ApiError(status, `The service failed on this request (${status || "no answer"}); try again, or ask an admin to look at its log.`);
  }
  return new ApiError(status, `The service refused this request (${status}).`);
}

/**
 * The data of an openapi-fetch result, or throw its error as an ApiError.
 *
 *     const runs = await unwrap(api.GET("/api/v1/runs", { params: { query } }));
 */
export async function unwrap<T>(
  pending: Promise<{ data?: T; error?: unknown; response: Response }>,
): Promise<T> {
  const { data, error, response } = await pending;
  if (!response.ok) throw toApiError(response.status, error);
  return data as T;
}

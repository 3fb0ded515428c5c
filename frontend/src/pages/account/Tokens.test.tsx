import { QueryClient, QueryClientProvider } from "@tanstack/react-query";
import { fireEvent, render, screen, waitFor } from "@testing-library/react";
import { afterEach, describe, expect, it, vi } from "vitest";
import { Tokens } from "./AccountPage";

// The client keeps the fetch it was made with: stub it before the modules load.
const fetchMock = vi.hoisted(() => {
  const mock = vi.fn();
  globalThis.fetch = mock as unknown as typeof fetch;
  return mock;
});

afterEach(() => fetchMock.mockReset());

const TOKEN = {
  id: 4,
  name: "ci",
  prefix: "pcail_abc",
  created_at: "2026-12-24T10:00:00Z",
  expires_at: "2027-03-24T10:00:00Z",
  revoked_at: null as string | null,
};
const json = (body: unknown, status = 200) =>
  new Response(status === 204 ? null : JSON.stringify(body), { status, headers: { "content-type": "application/json" } });

/** The service's token routes over one token that is made, then revoked. */
function service() {
  const tokens: (typeof TOKEN)[] = [];
  fetchMock.mockImplementation(async (request: Request) => {
    const path = new URL(request.url).pathname;
    if (request.method === "POST" && path === "/api/v1/auth/tokens") {
      tokens.push({ ...TOKEN });
      return json({ ...TOKEN, token: "pcail_abc_secret" }, 201);
    }
    if (request.method === "DELETE" && path === `/api/v1/auth/tokens/${TOKEN.id}`) {
      tokens[0].revoked_at = "2026-12-24T11:00:00Z";
      return json(null, 204);
    }
    return json(tokens);
  });
}

describe("Tokens", () => {
  it("takes a token's secret off the screen once it is revoked", async () => {
    service();
    const client = new QueryClient({ defaultOptions: { queries: { retry: false } } });
    render(
      <QueryClientProvider client={client}>
        <Tokens />
      </QueryClientProvider>,
    );
    fireEvent.change(screen.getByLabelText("Name"), { target: { value: "ci" } });
    fireEvent.change(screen.getByLabelText("Your password"), { target: { value: "a long password" } });
    fireEvent.click(screen.getByRole("button", { name: "Create token" }));
    expect(await screen.findByLabelText("New token")).toHaveTextContent("pcail_abc_secret");
    fireEvent.click(await screen.findByRole("button", { name: "Revoke ci" }));
    fireEvent.click(screen.getByRole("button", { name: "Confirm revoke ci" }));
    await waitFor(() => expect(screen.queryByLabelText("New token")).toBeNull());
    expect(screen.queryByText(/Copy this token now/)).toBeNull();
  });
});

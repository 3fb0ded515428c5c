import { QueryClient, QueryClientProvider } from "@tanstack/react-query";
import { render, screen } from "@testing-library/react";
import { describe, expect, it } from "vitest";
import type { RunPublic } from "../../api/client";
import { portableConfig, RunConfig } from "./RunConfig";

const CONFIG = { algo: "pcail", dataset: "/srv/pcail/data/suite/pendulum-pngail-s0.npz", seed: 0 };

describe("RunConfig", () => {
  it("names a suite or bundled dataset by its registry name, any other by its content", () => {
    const suite = { name: "suite/pendulum-pngail", source: "suite", content_hash: "ab12" };
    expect(portableConfig(CONFIG, suite).dataset).toBe("suite/pendulum-pngail");
    expect(portableConfig(CONFIG, { ...suite, source: "upload" }).dataset).toBe("sha256:ab12");
    expect(portableConfig(CONFIG, undefined)).toBe(CONFIG);
  });

  it("shows the config on the page without the server's path", () => {
    const client = new QueryClient({ defaultOptions: { queries: { staleTime: Infinity, retry: false } } });
    client.setQueryData(["dataset", 3], { id: 3, name: "suite/pendulum-pngail", source: "suite", content_hash: "ab12" });
    const run = { id: 7, dataset_id: 3, config: CONFIG } as unknown as RunPublic;
    render(
      <QueryClientProvider client={client}>
        <RunConfig run={run} />
      </QueryClientProvider>,
    );
    const shown = screen.getByLabelText("Run config").textContent ?? "";
    expect(JSON.parse(shown).dataset).toBe("suite/pendulum-pngail");
    expect(shown).not.toContain("/srv/");
  });
});

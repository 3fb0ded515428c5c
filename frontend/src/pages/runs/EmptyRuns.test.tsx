import { render, screen } from "@testing-library/react";
import { MemoryRouter } from "react-router-dom";
import { describe, expect, it } from "vitest";
import { EmptyRuns, splitTags } from "./RunsPage";

describe("the runs page without runs", () => {
  it("invites a researcher to launch a first run", () => {
    render(
      <MemoryRouter>
        <EmptyRuns filtered={false} canLaunch onClear={() => {}} />
      </MemoryRouter>,
    );
    expect(screen.getByRole("heading", { name: "No runs yet" })).toBeInTheDocument();
    expect(screen.getByRole("link", { name: "launch a run" })).toHaveAttribute("href", "/launch");
  });
  it("offers to clear filters that match nothing", () => {
    render(
      <MemoryRouter>
        <EmptyRuns filtered canLaunch onClear={() => {}} />
      </MemoryRouter>,
    );
    expect(screen.getByRole("button", { name: "Clear the filters" })).toBeInTheDocument();
  });
  it("splits tag parts on commas", () => {
    expect(splitTags(" abl, hopper ,,")).toEqual(["abl", "hopper"]);
    expect(splitTags("  ")).toBeUndefined();
  });
});

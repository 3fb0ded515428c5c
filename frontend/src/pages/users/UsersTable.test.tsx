import { fireEvent, render, screen, within } from "@testing-library/react";
import { describe, expect, it } from "vitest";
import type { UserPublic } from "../../api/client";
import { ROLE_DOC, UsersTable } from "./UsersPage";

const user = (id: number, email: string, over: Partial<UserPublic> = {}): UserPublic => ({
  id, email, full_name: "", role: "researcher", is_active: true, must_change_password: false,
  created_at: "2026-12-24T10:00:00Z", ...over,
});
const USERS = [
  user(1, "admin@lab.example", { role: "admin" }),
  user(2, "ann@lab.example", { role: "labeler", must_change_password: true }),
  user(3, "bob@lab.example", { is_active: false }),
];

function renderTable() {
  const sent: [number, unknown][] = [];
  render(<UsersTable users={USERS} selfId={1} busyId={undefined} onChange={(u, change) => sent.push([u.id, change])} />);
  return sent;
}

describe("UsersTable", () => {
  it("shows each user's role and state; an admin cannot demote or deactivate themselves", () => {
    renderTable();
    expect(screen.getByLabelText("Role of admin@lab.example")).toBeDisabled();
    expect(screen.getByLabelText("Role of ann@lab.example")).toHaveValue("labeler");
    const rows = screen.getAllByRole("row");
    expect(within(rows[2]).getByText("must change password")).toBeInTheDocument();
    expect(within(rows[3]).getByText("deactivated")).toBeInTheDocument();
    expect(screen.queryByLabelText("Deactivate admin@lab.example")).toBeNull();
    expect(screen.getByLabelText("Reactivate bob@lab.example")).toBeInTheDocument();
  });

  it("changes a role at once and deactivates only on confirmation", () => {
    const sent = renderTable();
    fireEvent.change(screen.getByLabelText("Role of ann@lab.example"), { target: { value: "researcher" } });
    expect(sent).toEqual([[2, { role: "researcher" }]]);
    fireEvent.click(screen.getByLabelText("Deactivate ann@lab.example"));
    expect(sent).toHaveLength(1); // armed, not done
    fireEvent.click(screen.getByRole("button", { name: "Keep" }));
    fireEvent.click(screen.getByLabelText("Deactivate ann@lab.example"));
    fireEvent.click(screen.getByRole("button", { name: "Confirm deactivate ann@lab.example" }));
    expect(sent).toEqual([
      [2, { role: "researcher" }],
      [2, { is_active: false }],
    ]);
  });

  it("resets a password of the minimum length after confirmation", () => {
    const sent = renderTable();
    fireEvent.click(screen.getByLabelText("Reset the password of bob@lab.example"));
    const input = screen.getByLabelText("New password for bob@lab.example");
    fireEvent.change(input, { target: { value: "short" } });
    expect(screen.getByRole("button", { name: "Set password" })).toBeDisabled();
    fireEvent.change(input, { target: { value: "a long new passphrase" } });
    fireEvent.click(screen.getByRole("button", { name: "Set password" }));
    expect(sent).toEqual([]);
    fireEvent.click(screen.getByRole("button", { name: "Confirm new password for bob@lab.example" }));
    expect(sent).toEqual([[3, { password: "a long new passphrase" }]]);
  });
});

describe("ROLE_DOC", () => {
  it("says what a labeler sees: run scores yes, the demonstrations' returns no", () => {
    expect(ROLE_DOC.labeler).not.toMatch(/no scores/);
    expect(ROLE_DOC.labeler).toMatch(/scores, not the demonstrations' returns/);
  });
});

import { render, screen, within } from "@testing-library/react";
import { describe, expect, it } from "vitest";
import type { Agreement } from "./api";
import { AgreementPanel } from "./AgreementPanel";

const agreement: Agreement = {
  labelers: ["ann", "ben"],
  items: 10,
  overlapped: 4,
  pairs: [{ a: "ann", b: "ben", items: 4, kappa: 0.5, observed: 0.75 }],
  krippendorff_alpha: 0.48,
  per_labeler: [
    { labeler: "ann", answered: 7, overlapped: 3, with_consensus: 1, confusion: [[1, 0], [0, 2]], gold_items: 2, gold_accuracy: 0.5 },
    { labeler: "ben", answered: 7, overlapped: 3, with_consensus: 2 / 3, confusion: [[1, 0], [1, 1]], gold_items: 2, gold_accuracy: 1 },
  ],
  status: { pending: 6, agreed: 3, review: 1, resolved: 0 },
  method: "sklearn",
};

describe("AgreementPanel", () => {
  it("shows kappa per pair, alpha, the consensus and gold bars and the confusion matrices", () => {
    render(<AgreementPanel agreement={agreement} />);
    expect(screen.getByLabelText("Krippendorff's alpha").textContent).toContain("0.480 (moderate)");
    const kappa = screen.getByRole("table", { name: "Cohen's kappa per pair" });
    expect(within(kappa).getAllByText("0.500 (4)")).toHaveLength(2);
    expect(screen.getByRole("img", { name: "Agreement with the consensus (overlapped items)" }).textContent).toContain("66.7 %");
    expect(screen.getByRole("img", { name: /gold items/ }).textContent).toContain("50.0 %");
    const ben = screen.getByRole("table", { name: "Confusion matrix of ben" });
    expect(within(ben).getAllByRole("row")[2].textContent).toBe("consensus 111");
  });
  it("draws no gold bars without gold items", () => {
    const none = { ...agreement, per_labeler: agreement.per_labeler.map((p) => ({ ...p, gold_items: 0, gold_accuracy: null })) };
    render(<AgreementPanel agreement={none} />);
    expect(screen.queryByRole("img", { name: /gold items/ })).toBeNull();
  });
});

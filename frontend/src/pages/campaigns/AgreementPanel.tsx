/**
 * A campaign's agreement (researchers): Cohen's kappa per pair as a heat
 * map, Krippendorff's alpha, each labeler's agreement with the consensus
 * and gold accuracy as bars, and their confusion matrices.
 */
import type { Agreement } from "./api";
import { barWidths, kappaColor, num, pct, strength } from "./figures";

const BAR = 220;

function Bars({ title, rows }: { title: string; rows: { name: string; value: number | null }[] }) {
  const widths = barWidths(rows.map((r) => r.value), BAR);
  const height = 22 * rows.length + 8;
  return (
    <figure className="bars">
      <figcaption>{title}</figcaption>
      <svg role="img" aria-label={title} width={BAR + 260} height={height}>
        {rows.map((r, i) => (
          <g key={r.name} transform={`translate(0, ${4 + 22 * i})`}>
            <text x={0} y={14} fontSize={12} fill="currentColor">
              {r.name}
            </text>
            <rect x={170} y={2} width={BAR} height={16} fill="var(--line)" />
            <rect x={170} y={2} width={widths[i]} height={16} fill="var(--accent)" />
            <text x={175 + BAR} y={14} fontSize={12} fill="currentColor">
              {pct(r.value)}
            </text>
          </g>
        ))}
      </svg>
    </figure>
  );
}

export function AgreementPanel({ agreement }: { agreement: Agreement }) {
  const names = agreement.labelers;
  const kappa = (a: string, b: string) =>
    agreement.pairs.find((p) => (p.a === a && p.b === b) || (p.a === b && p.b === a));
  const gold = agreement.per_labeler.some((p) => p.gold_items > 0);
  return (
    <section className="panel agreement" aria-label="Agreement">
      <h2>Agreement</h2>
      <p aria-label="Krippendorff's alpha">
        Krippendorff's alpha across all labelers: <strong>{num(agreement.krippendorff_alpha)}</strong> (
        {strength(agreement.krippendorff_alpha)}) · {agreement.overlapped} of {agreement.items} items overlapped ·
        status: {Object.entries(agreement.status).map(([k, v]) => `${v} ${k}`).join(", ")}
      </p>
      <table className="kappa" aria-label="Cohen's kappa per pair">
        <caption>Cohen's kappa per pair (items both answered)</caption>
        <thead>
          <tr>
            <th />
            {names.map((n) => (
              <th key={n} scope="col">{n}</th>
            ))}
          </tr>
        </thead>
        <tbody>
          {names.map((a) => (
            <tr key={a}>
              <th scope="row">{a}</th>
              {names.map((b) => {
                const p = a === b ? undefined : kappa(a, b);
                return (
                  <td key={b} style={{ background: kappaColor(p?.kappa) }} title={p ? `${p.items} items, ${pct(p.observed)} equal` : ""}>
                    {a === b ? "—" : p ? `${num(p.kappa)} (${p.items})` : ""}
                  </td>
                );
              })}
            </tr>
          ))}
        </tbody>
      </table>
      <Bars
        title="Agreement with the consensus (overlapped items)"
        rows={agreement.per_labeler.map((p) => ({ name: p.labeler, value: p.with_consensus }))}
      />
      {gold && (
        <Bars
          title="Accuracy on hidden gold items (researchers only)"
          rows={agreement.per_labeler.map((p) => ({ name: `${p.labeler} (${p.gold_items})`, value: p.gold_accuracy }))}
        />
      )}
      <div className="confusions">
        {agreement.per_labeler.map((p) => (
          <table key={p.labeler} className="confusion" aria-label={`Confusion matrix of ${p.labeler}`}>
            <caption>{p.labeler} against the consensus</caption>
            <thead>
              <tr>
                <th />
                <th scope="col">said 0</th>
                <th scope="col">said 1</th>
              </tr>
            </thead>
            <tbody>
              {p.confusion.map((row, i) => (
                <tr key={i}>
                  <th scope="row">consensus {i}</th>
                  {row.map((n, j) => (
                    <td key={j}>{n}</td>
                  ))}
                </tr>
              ))}
            </tbody>
          </table>
        ))}
      </div>
      <p className="muted">{agreement.method}</p>
    </section>
  );
}

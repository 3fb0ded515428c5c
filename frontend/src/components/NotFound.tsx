/** A page for something that is not there, with a way back. */
import { Link } from "react-router-dom";

export function NotFound({ title, detail, back = "/runs", backLabel = "Back to the runs" }: {
  title: string;
  detail?: string;
  back?: string;
  backLabel?: string;
}) {
  return (
    <section className="panel not-found" aria-labelledby="not-found-title">
      <h1 id="not-found-title">{title}</h1>
      {detail && <p>{detail}</p>}
      <p>
        <Link to={back}>{backLabel}</Link>
      </p>
    </section>
  );
}

/** The runs table (filled in by the Runs page work). */
export function RunsPage() {
  return <h1>Runs</h1>;
}

/** Checkboxes choosing which per-step series a chart shows. */
import type { SeriesOption } from "./trajectorySeries";
import "./StepChart.css";

type Props = {
  options: SeriesOption[];
  picked: string[];
  onChange: (picked: string[]) => void;
  /** The group's accessible name. */
  name?: string;
};

export function SeriesPicker({ options, picked, onChange, name = "Series" }: Props) {
  const toggle = (key: string, on: boolean) =>
    onChange(on ? [...picked, key] : picked.filter((k) => k !== key));
  return (
    <fieldset className="series-picker">
      <legend>{name}</legend>
      {options.map((o) => (
        <label key={o.key}>
          <input
            type="checkbox"
            checked={picked.includes(o.key)}
            onChange={(e) => toggle(o.key, e.target.checked)}
          />{" "}
          {o.label}
        </label>
      ))}
    </fieldset>
  );
}

/** One generated config field: its input, default, documentation and problem. */
import { kind, toText, type ConfigField } from "./form";

type Props = {
  field: ConfigField;
  value: string;
  defaultText: string;
  problem?: string | null;
  onChange: (value: string) => void;
  onBlur?: () => void;
};

export function FieldInput({ field, value, defaultText, problem, onChange, onBlur }: Props) {
  const id = `field-${field.name.replace(/\./g, "-")}`;
  const k = kind(field);
  const described = `${id}-doc${problem ? ` ${id}-problem` : ""}`;
  const common = {
    id,
    "aria-invalid": problem ? true : undefined,
    "aria-describedby": described,
    onBlur,
  };
  return (
    <div className="field">
      <label htmlFor={id}>{field.name}</label>
      {k === "bool" ? (
        <input
          {...common}
          type="checkbox"
          checked={value === "true"}
          onChange={(e) => onChange(e.target.checked ? "true" : "false")}
        />
      ) : k === "choice" ? (
        <select {...common} value={value} onChange={(e) => onChange(e.target.value)}>
          {field.choices!.map((c) => (
            <option key={c}>{c}</option>
          ))}
        </select>
      ) : (
        <input
          {...common}
          type="text"
          inputMode={k === "int" ? "numeric" : k === "float" ? "decimal" : undefined}
          value={value}
          onChange={(e) => onChange(e.target.value)}
        />
      )}
      <span className="doc" id={`${id}-doc`}>
        {field.doc} (default {toText(defaultText) || "none"})
      </span>
      {problem && (
        <span className="problem" id={`${id}-problem`} role="alert">
          {field.name}: {problem}
        </span>
      )}
    </div>
  );
}

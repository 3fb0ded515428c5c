/**
 * The page registry: each entry is one route; those with a `label` are also
 * links in the navigation. The layout shows an entry only to its `roles`.
 * A page owner adds one entry here and keeps the page in `pages/<name>/`.
 */
import type { ReactNode } from "react";
import type { Role } from "./api/client";
import { DrivePage } from "./pages/drive/DrivePage";
import { DatasetsPage } from "./pages/datasets/DatasetsPage";
import { LabelingPage } from "./pages/labeling/LabelingPage";
import { ComparePage } from "./pages/compare/ComparePage";
import { LaunchPage } from "./pages/launch/LaunchPage";
import { RunPage } from "./pages/run/RunPage";
import { RunsPage } from "./pages/runs/RunsPage";

export type PageEntry = {
  /** A react-router path (`/runs`, `/runs/:id`). */
  path: string;
  /** The navigation link's text; entries without one are not in the navigation. */
  label?: string;
  /** Who may open it. */
  roles: Role[];
  element: ReactNode;
};

const everyone: Role[] = ["admin", "researcher", "labeler"];
export const researchers: Role[] = ["admin", "researcher"];

export const routes: PageEntry[] = [
  { path: "/runs", label: "Runs", roles: everyone, element: <RunsPage /> },
  { path: "/runs/:id", roles: everyone, element: <RunPage /> },
  { path: "/launch", label: "Launch", roles: researchers, element: <LaunchPage /> },
  { path: "/compare", label: "Compare", roles: everyone, element: <ComparePage /> },
  { path: "/datasets", label: "Datasets", roles: everyone, element: <DatasetsPage /> },
  { path: "/labeling", label: "Labeling", roles: everyone, element: <LabelingPage /> },
  { path: "/drive", label: "Drive", roles: everyone, element: <DrivePage /> },
];

/**
 * The page registry: each entry is one route; those with a `label` are also
 * links in the navigation. The layout shows an entry only to its `roles`.
 * A page owner adds one entry here and keeps the page in `pages/<name>/`
 * (loaded with `later`, so each page is its own chunk of the bundle).
 */
import { lazy, type ComponentType, type ReactNode } from "react";
import type { Role } from "./api/client";
import { RunsPage } from "./pages/runs/RunsPage";

/**
 * A page loaded on first visit (its own chunk, e.g. three.js only for Drive);
 * the router shows "Loading…" meanwhile.
 */
function later<M>(load: () => Promise<M>, name: keyof M) {
  return lazy(async () => ({ default: (await load())[name] as ComponentType }));
}

const DrivePage = later(() => import("./pages/drive/DrivePage"), "DrivePage");
const DatasetsPage = later(() => import("./pages/datasets/DatasetsPage"), "DatasetsPage");
const LabelingPage = later(() => import("./pages/labeling/LabelingPage"), "LabelingPage");
const CampaignsPage = later(() => import("./pages/campaigns/CampaignsPage"), "CampaignsPage");
const ComparePage = later(() => import("./pages/compare/ComparePage"), "ComparePage");
const LaunchPage = later(() => import("./pages/launch/LaunchPage"), "LaunchPage");
const RunPage = later(() => import("./pages/run/RunPage"), "RunPage");
const AccountPage = later(() => import("./pages/account/AccountPage"), "AccountPage");
const UsersPage = later(() => import("./pages/users/UsersPage"), "UsersPage");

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
  { path: "/campaigns", label: "Campaigns", roles: everyone, element: <CampaignsPage /> },
  { path: "/drive", label: "Drive", roles: everyone, element: <DrivePage /> },
  { path: "/account", label: "Account", roles: everyone, element: <AccountPage /> },
  { path: "/users", label: "Users", roles: ["admin"], element: <UsersPage /> },
];

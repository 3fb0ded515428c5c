/** The words of the Practice summary. */

/** `3 episodes, 1 finished (2 stopped early are not counted)`. */
export function totalsText(all: number, finished: number): string {
  const stopped = all - finished;
  const head = `${all} ${all === 1 ? "episode" : "episodes"}, ${finished} finished`;
  return stopped > 0 ? `${head} (${stopped} stopped early ${stopped === 1 ? "is" : "are"} not counted)` : head;
}

// A one-line progress bar on standard error while a long input is analysed, only on a terminal: piped or redirected
// output (CI logs, `2> log`) gets nothing, so the CLI's stderr stays its error messages.

/** Inputs shorter than this finish before a bar would help. */
export const PROGRESS_MIN_SECONDS = 10;
const BAR_WIDTH = 30;

/** `[#########---------------------]  30%  9.0 / 30.0 s` for `doneSeconds` of `totalSeconds`. */
export function progressLine(doneSeconds: number, totalSeconds: number, label: string): string {
  const fraction = Math.min(1, Math.max(0, doneSeconds / totalSeconds));
  const filled = Math.round(fraction * BAR_WIDTH);
  const percent = `${Math.floor(fraction * 100)}%`.padStart(4);
  return `[${'#'.repeat(filled)}${'-'.repeat(BAR_WIDTH - filled)}] ${percent}  ${Math.min(doneSeconds, totalSeconds).toFixed(1)} / ${totalSeconds.toFixed(1)} s  ${label}`;
}

export class ProgressBar {
  private readonly shown: boolean;
  private lastPercent = -1;

  /**
   * @param write where the bar goes (standard error)
   * @param isTerminal whether that is a terminal (`process.stderr.isTTY`)
   * @param totalSeconds length of the input; undefined (unknown) or short: no bar
   */
  constructor(
    private readonly write: (text: string) => void,
    isTerminal: boolean,
    private readonly totalSeconds: number | undefined,
    private readonly label: string,
  ) {
    this.shown = isTerminal && totalSeconds !== undefined && totalSeconds >= PROGRESS_MIN_SECONDS;
  }

  /** Redraws the bar when the whole percentage changed: at most 101 writes per input. */
  update(doneSeconds: number): void {
    if (!this.shown) return;
    const percent = Math.floor(Math.min(1, doneSeconds / this.totalSeconds!) * 100);
    if (percent === this.lastPercent) return;
    this.lastPercent = percent;
    this.write(`\r${progressLine(doneSeconds, this.totalSeconds!, this.label)}`);
  }

  /** Clears the line, so what comes next starts at column 0. */
  finish(): void {
    if (this.shown && this.lastPercent >= 0) this.write('\r\x1b[2K');
  }
}

// The element's clock. While it is visible: one tick per animation frame, rendered. While it is off-screen or the
// document is hidden: nothing is drawn, but a slow timer still advances the runtime so that its speech events fire
// and `speak()` settles while nobody watches.

/** Ticks while hidden, ms apart (browsers throttle hidden pages' timers to about 1 s anyway). */
const HIDDEN_TICK_MS = 250;
/** The longest step handed to a tick, seconds: after a pause, the face moves on instead of jumping. */
const MAX_STEP_SECONDS = 0.1;

export type Tick = (deltaTime: number, render: boolean) => void;

export class FrameLoop {
  private frameRequest: number | undefined;
  private hiddenTimer: ReturnType<typeof setInterval> | undefined;
  private lastMs: number | undefined;
  private visible = false;
  private running = false;

  constructor(private readonly tick: Tick) {}

  /** Whether frames are being drawn now. */
  get rendering(): boolean {
    return this.running && this.visible;
  }

  start(): void {
    this.running = true;
    this.schedule();
  }

  setVisible(visible: boolean): void {
    if (visible === this.visible) return;
    this.visible = visible;
    if (this.running) this.schedule();
  }

  stop(): void {
    this.running = false;
    this.clear();
  }

  private schedule(): void {
    this.clear();
    if (!this.running) return;
    if (this.visible) this.frameRequest = requestAnimationFrame(this.onFrame);
    else this.hiddenTimer = setInterval(() => this.step(false), HIDDEN_TICK_MS);
  }

  private readonly onFrame = (): void => {
    this.frameRequest = requestAnimationFrame(this.onFrame);
    this.step(true);
  };

  private step(render: boolean): void {
    const now = performance.now();
    const deltaTime = this.lastMs === undefined ? 0 : Math.min(MAX_STEP_SECONDS, (now - this.lastMs) / 1000);
    this.lastMs = now;
    this.tick(deltaTime, render);
  }

  private clear(): void {
    if (this.frameRequest !== undefined) cancelAnimationFrame(this.frameRequest);
    if (this.hiddenTimer !== undefined) clearInterval(this.hiddenTimer);
    this.frameRequest = undefined;
    this.hiddenTimer = undefined;
  }
}

// When a `speak()` has been played: its sound ended (the runtime's 'sourceend') and its speech, if any began, has
// ended too (so 'speechend' comes before the promise settles). Another play, `stop()` or a reset settles it `false`.

/** After the sound ended inside speech, the longest wait for its 'speechend', ms (a hangover is 0.25 s). */
const SPEECH_END_GRACE_MS = 1000;

export class PlayTracker {
  private current: { promise: Promise<boolean>; resolve: (completed: boolean) => void } | undefined;
  private inSpeech = false;
  private soundEnded = false;
  private grace: ReturnType<typeof setTimeout> | undefined;

  /** Starts tracking a new play (the one before settles `false`); resolves `true` once it has been played. */
  begin(): Promise<boolean> {
    this.settle(false);
    let resolve!: (completed: boolean) => void;
    const promise = new Promise<boolean>((done) => (resolve = done));
    this.current = { promise, resolve };
    this.inSpeech = false;
    this.soundEnded = false;
    return promise;
  }

  isCurrent(promise: Promise<boolean>): boolean {
    return this.current?.promise === promise;
  }

  speechStarted(): void {
    this.inSpeech = true;
  }

  speechEnded(): void {
    this.inSpeech = false;
    if (this.soundEnded) this.settle(true);
  }

  sourceEnded(): void {
    if (!this.current) return;
    this.soundEnded = true;
    if (!this.inSpeech) this.settle(true);
    else this.grace = setTimeout(() => this.settle(true), SPEECH_END_GRACE_MS);
  }

  /** Settles the current play, if any. */
  settle(completed: boolean): void {
    clearTimeout(this.grace);
    this.grace = undefined;
    const current = this.current;
    this.current = undefined;
    current?.resolve(completed);
  }
}

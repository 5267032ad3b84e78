// Speech start / end from the signal level: RMS over 10 ms blocks at the model's rate, with hysteresis (start above
// `startThresholdDb`, end after `hangoverSeconds` below `endThresholdDb`) so one quiet consonant does not end speech.

export interface SpeechActivityOptions {
  /** dBFS of block RMS above which speech starts. */
  startThresholdDb: number;
  /** dBFS below which speech may end (≤ startThresholdDb). */
  endThresholdDb: number;
  /** Seconds below endThresholdDb before speech ends. */
  hangoverSeconds: number;
}

export const DEFAULT_SPEECH_ACTIVITY: SpeechActivityOptions = {
  startThresholdDb: -45,
  endThresholdDb: -50,
  hangoverSeconds: 0.25,
};

export type SpeechEvent = { kind: 'speechstart' | 'speechend'; /** seconds on the stream's clock */ time: number };

export class SpeechActivityDetector {
  private readonly blockSamples: number;
  private sumSquares = 0;
  private inBlock = 0;
  private samplesSeen = 0;
  private speaking = false;
  private quietSince = -1;

  constructor(
    private readonly sampleRateHz: number,
    private readonly options: SpeechActivityOptions = DEFAULT_SPEECH_ACTIVITY,
  ) {
    this.blockSamples = Math.max(1, Math.round(sampleRateHz / 100));
  }

  get isSpeaking(): boolean {
    return this.speaking;
  }

  /** Consumes samples; returns the transitions they contain, with `startTime` the clock time of the stream's sample 0. */
  push(samples: Float32Array, startTime: number): SpeechEvent[] {
    const events: SpeechEvent[] = [];
    for (let i = 0; i < samples.length; i += 1) {
      this.sumSquares += samples[i]! * samples[i]!;
      this.inBlock += 1;
      this.samplesSeen += 1;
      if (this.inBlock < this.blockSamples) continue;
      const levelDb = 10 * Math.log10(this.sumSquares / this.inBlock + 1e-12);
      const blockStart = startTime + (this.samplesSeen - this.inBlock) / this.sampleRateHz;
      this.sumSquares = 0;
      this.inBlock = 0;
      if (!this.speaking && levelDb > this.options.startThresholdDb) {
        this.speaking = true;
        this.quietSince = -1;
        events.push({ kind: 'speechstart', time: blockStart });
      } else if (this.speaking) {
        if (levelDb >= this.options.endThresholdDb) this.quietSince = -1;
        else if (this.quietSince < 0) this.quietSince = blockStart;
        else if (blockStart + this.blockSamples / this.sampleRateHz - this.quietSince >= this.options.hangoverSeconds) {
          this.speaking = false;
          events.push({ kind: 'speechend', time: this.quietSince });
          this.quietSince = -1;
        }
      }
    }
    return events;
  }

  /** End of the signal: ends speech if it was on. */
  flush(startTime: number): SpeechEvent[] {
    if (!this.speaking) return [];
    this.speaking = false;
    return [
      {
        kind: 'speechend',
        time: this.quietSince >= 0 ? this.quietSince : startTime + this.samplesSeen / this.sampleRateHz,
      },
    ];
  }

  reset(): void {
    this.sumSquares = 0;
    this.inBlock = 0;
    this.samplesSeen = 0;
    this.speaking = false;
    this.quietSince = -1;
  }
}

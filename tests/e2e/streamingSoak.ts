// A long TTS stream driven faster than real time, inside the runtime's test page (loaded as `window.streamingSoak`
// by runtimeTestPage.ts): a pushSource fed in chunks, played by a real OfflineAudioContext that renders only as far
// as the test lets it (suspend points), with `update` called at every step as a render loop would. The pushed
// signal is square-wave bursts in silence; the energy→jaw test model opens the jaw in each burst, so every burst
// gives two instants to compare: when its sound is rendered (an AnalyserNode on what the library plays) and when
// the face's jaw crosses half open (the model frames, interpolated as the face does). Their difference must not
// drift. Used by tests/e2e/runtime-soak.test.ts (minutes of audio) and scripts/bench-soak.ts (30 minutes).

export interface StreamingSoakOptions {
  /** URL of the energy→jaw model's sidecar. */
  modelUrl: string;
  /** Rate of the pushed audio, Hz (a TTS rate: exercises the resampler's fractional ratio). */
  pushRateHz: number;
  /** The OfflineAudioContext's rate, Hz (low: its output buffer holds the whole run). */
  contextRateHz: number;
  /** Audio to stream in all, s. */
  totalSeconds: number;
  /** Audio pushed, and rendered, per step, s. */
  chunkSeconds: number;
  /** A burst starts every this many seconds of audio... */
  burstPeriodSeconds: number;
  /** ...this far into its period, s... */
  burstOffsetSeconds: number;
  /** ...and lasts this long, s. */
  burstSeconds: number;
}

export interface SoakProgress {
  /** Audio pushed and rendered so far, s. */
  audioSeconds: number;
  /** Model frames emitted so far. */
  frames: number;
  /** Utterances begun (1 unless the queue ran dry: every frame index 0 starts one). */
  utterances: number;
  /** Per burst: context time (s) its sound was first rendered, and when the face's jaw crossed half open. */
  bursts: { soundTime: number; faceTime: number }[];
  /** Largest |chunk start − previous start − chunk duration| of the scheduled chunks, s. */
  maxScheduleError: number;
  /** Shown jaw (FAP 3) in the middle of each burst (min) and of each silence (max), FAP units. */
  minJawInBursts: number;
  maxJawInSilence: number;
  /** Every shown FAP value was finite. */
  allFinite: boolean;
}

/** Jaw opening (FAP units) at which the face counts as open: half of the test model's 400. */
const HALF_OPEN = 200;
/** Sample amplitude above which the analyser counts the sound as started (the bursts are at 0.5). */
const SOUND_THRESHOLD = 0.1;
const ANALYSER_SAMPLES = 2048;

export class StreamingSoak {
  private readonly progress: SoakProgress = {
    audioSeconds: 0,
    frames: 0,
    utterances: 0,
    bursts: [],
    maxScheduleError: 0,
    minJawInBursts: Infinity,
    maxJawInSilence: -Infinity,
    allFinite: true,
  };
  private readonly faceTimes: number[] = [];
  private readonly soundTimes: number[] = [];
  private readonly scratch = new Float32Array(ANALYSER_SAMPLES);
  private pushedSamples = 0;
  private lastStart: number | undefined;
  private previousFrame: { time: number; jaw: number } | undefined;
  /** Context time at which the first pushed sample plays, s. */
  private firstSampleTime = NaN;
  private rendering: Promise<AudioBuffer> | undefined;

  private constructor(
    private readonly options: StreamingSoakOptions,
    private readonly context: OfflineAudioContext,
    private readonly speech: import('../../src/speechface.ts').SpeechFace,
    private readonly tts: import('../../src/sources/index.ts').PushSource,
    private readonly analyser: AnalyserNode,
  ) {
    speech.on('frame', (frame) => this.onFrame(frame.index, frame.time, frame.values[3]!));
  }

  /** Creates the context, the SpeechFace and its push source, rendered up to the first suspend point. */
  static async start(options: StreamingSoakOptions): Promise<StreamingSoak> {
    const { SpeechFace, pushSource } = window.speechface;
    const rate = options.contextRateHz;
    const context = new OfflineAudioContext({
      numberOfChannels: 1,
      length: Math.ceil((options.totalSeconds + 2) * rate),
      sampleRate: rate,
    });
    const speech = await SpeechFace.create({
      model: options.modelUrl,
      audioContext: context as unknown as AudioContext,
    });
    const analyser = context.createAnalyser();
    analyser.fftSize = ANALYSER_SAMPLES;
    const silent = context.createGain();
    silent.gain.value = 0;
    analyser.connect(silent).connect(context.destination); // pulled by the graph
    const tts = pushSource();
    const soak = new StreamingSoak(options, context, speech, tts, analyser);
    const quantum = 128 / rate;
    const firstStop = context.suspend(quantum);
    soak.rendering = context.startRendering();
    await firstStop;
    void context.suspend(2 * quantum); // connect() resumes the context; it stops again here
    await speech.connect(tts);
    return soak;
  }

  /** Pushes and renders `seconds` more audio (whole chunks), calling `update` once per chunk. */
  async advance(seconds: number): Promise<SoakProgress> {
    const { pushRateHz, chunkSeconds } = this.options;
    const chunkSamples = Math.round(chunkSeconds * pushRateHz);
    const end = Math.min(this.options.totalSeconds, this.progress.audioSeconds + seconds) * pushRateHz;
    const chunk = new Float32Array(chunkSamples);
    while (this.pushedSamples + chunkSamples <= end + 0.5) {
      this.fillChunk(chunk);
      const startsBefore = window.scheduledStarts.length;
      await this.tts.append(chunk, pushRateHz);
      this.tapNewNodes(startsBefore);
      this.pushedSamples += chunkSamples;
      // Render to half a chunk before the end of what is queued: the queue never runs dry.
      const queuedUntil = this.firstSampleTime + this.pushedSamples / pushRateHz;
      await this.renderUntil(queuedUntil - chunkSeconds / 2);
      this.showFrame(chunkSeconds);
    }
    this.progress.audioSeconds = this.pushedSamples / pushRateHz;
    return this.snapshot();
  }

  /** Ends the stream, releases everything and lets the context render to its end. */
  async finish(): Promise<SoakProgress> {
    await this.tts.flush();
    await this.speech.dispose();
    const rendering = this.rendering;
    await this.context.resume().catch(() => undefined);
    await rendering;
    return this.snapshot();
  }

  private snapshot(): SoakProgress {
    const bursts = this.faceTimes.slice(0, this.soundTimes.length).map((faceTime, k) => ({
      soundTime: this.soundTimes[k]!,
      faceTime,
    }));
    return { ...this.progress, bursts };
  }

  /** The next chunk of the pushed signal: bursts of a 500 Hz square wave at 0.5, silence between. */
  private fillChunk(chunk: Float32Array): void {
    const { pushRateHz, burstPeriodSeconds, burstOffsetSeconds, burstSeconds } = this.options;
    const period = Math.round(burstPeriodSeconds * pushRateHz);
    const from = Math.round(burstOffsetSeconds * pushRateHz);
    const to = from + Math.round(burstSeconds * pushRateHz);
    const halfWave = pushRateHz / 1000;
    for (let i = 0; i < chunk.length; i += 1) {
      const inPeriod = (this.pushedSamples + i) % period;
      chunk[i] = inPeriod >= from && inPeriod < to ? (Math.floor((inPeriod - from) / halfWave) % 2 ? -0.5 : 0.5) : 0;
    }
  }

  /** Routes the nodes the library just started into the analyser, checks their schedule, and forgets them. */
  private tapNewNodes(startsBefore: number): void {
    for (const node of window.playedNodes) node.connect(this.analyser);
    for (const start of window.scheduledStarts.slice(startsBefore)) {
      if (this.lastStart === undefined) this.firstSampleTime = start.when;
      else
        this.progress.maxScheduleError = Math.max(
          this.progress.maxScheduleError,
          Math.abs(start.when - this.lastStart - this.options.chunkSeconds),
        );
      this.lastStart = start.when;
    }
    // The test page records every node and start; a 30-minute run must not keep them.
    window.playedNodes.length = 0;
    window.scheduledStarts.length = 0;
  }

  /** Resumes rendering and waits until the context stands at `time` (rounded down to a render quantum), s. */
  private async renderUntil(time: number): Promise<void> {
    const quantum = 128 / this.context.sampleRate;
    const stop = Math.floor(time / quantum) * quantum;
    if (stop <= this.context.currentTime) return;
    const stopped = this.context.suspend(stop);
    await this.context.resume();
    await stopped;
    this.findSoundOnset();
  }

  /** After rendering: if a burst's start was rendered since the last look, its context time from the analyser. */
  private findSoundOnset(): void {
    const { burstPeriodSeconds, burstOffsetSeconds } = this.options;
    const k = this.soundTimes.length;
    const expected = this.firstSampleTime + k * burstPeriodSeconds + burstOffsetSeconds;
    const now = this.context.currentTime;
    const windowSeconds = ANALYSER_SAMPLES / this.context.sampleRate;
    if (now < expected + 0.01 || now > expected + windowSeconds - 0.01) return;
    this.analyser.getFloatTimeDomainData(this.scratch);
    const first = this.scratch.findIndex((sample) => Math.abs(sample) > SOUND_THRESHOLD);
    if (first >= 0) this.soundTimes.push(now - (ANALYSER_SAMPLES - first) / this.context.sampleRate);
  }

  /** One render-loop tick: the face shown now, checked against where the bursts are. */
  private showFrame(deltaTime: number): void {
    const shown = this.speech.update(deltaTime);
    for (const value of shown.values) if (!Number.isFinite(value)) this.progress.allFinite = false;
    const { burstPeriodSeconds: period, burstOffsetSeconds: offset, burstSeconds } = this.options;
    const time = shown.time - this.firstSampleTime; // s into the pushed signal
    if (time < offset) return;
    const jaw = shown.values[3]!;
    // Within 60 ms (more than half a step) of the middle of a burst, or of the silence after it.
    const near = (middle: number) => {
      const distance = (((time - middle) % period) + period) % period;
      return Math.min(distance, period - distance) < 0.06;
    };
    if (near(offset + burstSeconds / 2)) this.progress.minJawInBursts = Math.min(this.progress.minJawInBursts, jaw);
    if (near(offset + burstSeconds + (period - burstSeconds) / 2))
      this.progress.maxJawInSilence = Math.max(this.progress.maxJawInSilence, jaw);
  }

  private onFrame(index: number, time: number, jaw: number): void {
    this.progress.frames += 1;
    if (index === 0) this.progress.utterances += 1;
    const previous = this.previousFrame;
    if (previous && previous.jaw < HALF_OPEN && jaw >= HALF_OPEN)
      this.faceTimes.push(previous.time + ((HALF_OPEN - previous.jaw) / (jaw - previous.jaw)) * (time - previous.time));
    this.previousFrame = { time, jaw };
  }
}

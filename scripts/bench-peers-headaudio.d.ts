// Types of the part of @met4citizen/headaudio (which ships none) that scripts/bench-peers-page.ts uses.
declare module '@met4citizen/headaudio/modules/headaudio.mjs' {
  export class HeadAudio extends AudioWorkletNode {
    constructor(
      context: BaseAudioContext,
      options?: { processorOptions?: Record<string, unknown>; parameterData?: Record<string, number> },
    );
    /** Loads a viseme model (e.g. dist/model-en-mixed.bin). */
    loadModel(url: string, reset?: boolean): Promise<void>;
    /** Oculus viseme blend-shape values, 0..1, as they change. */
    onvalue: ((key: string, value: number) => void) | null;
    /** Advances the easing by `deltaMs` milliseconds. */
    update(deltaMs: number): void;
  }
}

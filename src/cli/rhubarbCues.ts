// FAP frames → Rhubarb Lip Sync mouth cues (shapes A-H and X), written as the JSON and TSV that Rhubarb writes, so
// the 2D tools and plugins that read Rhubarb's output (After Effects, Moho, Spine, Godot/Unity scripts) take ours.
//
// Each frame's mouth FAPs are solved into MPEG-4 viseme weights (FapToVisemes, the bounded least squares the avatar
// binding uses), then:
//   X  rest: the visemes together weigh under 0.1 (the mouth of a pause)
//   A  closed lips (p b m)                     ← PP heaviest
//   G  upper teeth on the lower lip (f v)      ← FF heaviest
//   H  tongue raised behind the teeth (l)      ← nn heaviest (needs the tongue FAPs 44-46: a model that does not
//                                                 drive them gives no H)
//   E  slightly rounded (ao, er)               ← RR + oh heaviest
//   F  puckered (uw, ow, w)                    ← ou heaviest
//   otherwise (the open group: TH DD kk CH SS aa E ih) graded by the lip opening −FAP4 − FAP5 (FAP units; the
//   presets open consonants and "ih" to 380-520, "E" to 710, "aa" to 1100):
//   B  slightly open, clenched teeth (most consonants, "ee")  ← opening < 600
//   C  open (eh, ih, ah, ey)                   ← 600 ≤ opening < 900
//   D  wide open (aa, ae, ay, aw)              ← opening ≥ 900
// Consecutive frames of one shape are merged into one cue, as Rhubarb does. Times are in seconds with two decimals
// (Rhubarb's centiseconds); cues are contiguous from 0 to the end of the audio.
import type { FapValues } from '../fap/fapFrame.ts';
import type { ModelFrame } from '../inference/fapStream.ts';
import { FapToVisemes } from '../retarget/fapToVisemes.ts';
import { jsonItems, type FrameText, type FramesMeta } from './formatFrames.ts';

export const RHUBARB_SHAPES = ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H', 'X'] as const;
export type RhubarbShape = (typeof RHUBARB_SHAPES)[number];

/** MPEG-4 viseme (1-14, `VISEMES`) → its group: a Rhubarb shape, or 'open' (graded by the lip opening). */
export const VISEME_RHUBARB_GROUPS: Readonly<Record<number, 'A' | 'E' | 'F' | 'G' | 'H' | 'open'>> = {
  1: 'A',
  2: 'G',
  3: 'open',
  4: 'open',
  5: 'open',
  6: 'open',
  7: 'open',
  8: 'H',
  9: 'E',
  10: 'open',
  11: 'open',
  12: 'open',
  13: 'E',
  14: 'F',
};

/** Below this total viseme weight the mouth is at rest: X. */
export const REST_VISEME_WEIGHT = 0.1;
/** Lip opening −FAP4 − FAP5 (FAP units) from which the open group is C, and D. */
export const OPEN_MOUTH_C = 600;
export const OPEN_MOUTH_D = 900;

const VISEME_NUMBERS = Object.keys(VISEME_RHUBARB_GROUPS).map(Number);

/** Picks one Rhubarb shape per FAP frame. Holds the solver's scratch: one per stream. */
export class RhubarbShapePicker {
  private readonly visemes = new FapToVisemes(VISEME_NUMBERS);
  private readonly groupWeights = new Map<string, number>();

  pick(values: FapValues): RhubarbShape {
    const weights = this.visemes.solve(values);
    this.groupWeights.clear();
    let total = 0;
    VISEME_NUMBERS.forEach((viseme, i) => {
      const group = VISEME_RHUBARB_GROUPS[viseme]!;
      this.groupWeights.set(group, (this.groupWeights.get(group) ?? 0) + weights[i]!);
      total += weights[i]!;
    });
    if (total < REST_VISEME_WEIGHT) return 'X';
    let best = 'open';
    for (const [group, weight] of this.groupWeights) if (weight > (this.groupWeights.get(best) ?? 0)) best = group;
    if (best !== 'open') return best as RhubarbShape;
    const opening = -values[4]! - values[5]!;
    return opening < OPEN_MOUTH_C ? 'B' : opening < OPEN_MOUTH_D ? 'C' : 'D';
  }
}

export interface MouthCue {
  /** Seconds from the first sample. */
  start: number;
  end: number;
  value: RhubarbShape;
}

/** Rhubarb's `formatDuration`: seconds with two decimals. */
const centiseconds = (seconds: number): string => (Math.round(seconds * 100) / 100).toFixed(2);

/**
 * Cues as frames come: `push` returns the cues that a change of shape closed; `finish` the last one, ended at the
 * end of the audio. Frame n's shape holds from its time to the next frame's; the first cue starts at 0.
 */
export class MouthCueTrack {
  private readonly picker = new RhubarbShapePicker();
  private open: { start: number; value: RhubarbShape } | undefined;

  push(frames: readonly ModelFrame[]): MouthCue[] {
    const closed: MouthCue[] = [];
    for (const frame of frames) {
      const value = this.picker.pick(frame.values);
      if (this.open === undefined) this.open = { start: 0, value };
      else if (value !== this.open.value && centiseconds(frame.time) !== centiseconds(this.open.start)) {
        closed.push({ ...this.open, end: frame.time });
        this.open = { start: frame.time, value };
      }
    }
    return closed;
  }

  /** @param endSeconds the end of the audio */
  finish(endSeconds: number): MouthCue[] {
    const last = this.open ?? { start: 0, value: 'X' as const }; // Rhubarb: an empty animation is one X cue
    this.open = undefined;
    return [{ ...last, end: Math.max(endSeconds, last.start) }];
  }
}

/** `{"metadata":{"soundFile","duration"},"mouthCues":[{"start","end","value"}]}`, laid out as Rhubarb does. */
export function rhubarbJsonText(meta: FramesMeta): FrameText {
  const track = new MouthCueTrack();
  const items = jsonItems();
  const cueText = (cues: readonly MouthCue[]): string =>
    items(
      cues.map(
        (cue) =>
          `\n    { "start": ${centiseconds(cue.start)}, "end": ${centiseconds(cue.end)}, "value": "${cue.value}" }`,
      ),
    );
  return {
    get head() {
      return `{\n  "metadata": {\n    "soundFile": ${JSON.stringify(meta.soundFile)},\n    "duration": ${centiseconds(meta.inputSeconds)}\n  },\n  "mouthCues": [`;
    },
    rows: (frames) => cueText(track.push(frames)),
    get tail() {
      return `${cueText(track.finish(meta.inputSeconds))}\n  ]\n}\n`;
    },
  };
}

/** Rhubarb's TSV: `start<TAB>value` per cue, then the end of the last cue with X (the mouth closes). */
export function rhubarbTsvText(meta: FramesMeta): FrameText {
  const track = new MouthCueTrack();
  const cueText = (cues: readonly MouthCue[]): string =>
    cues.map((cue) => `${centiseconds(cue.start)}\t${cue.value}\n`).join('');
  return {
    head: '',
    rows: (frames) => cueText(track.push(frames)),
    get tail() {
      const last = track.finish(meta.inputSeconds);
      return `${cueText(last)}${centiseconds(last[0]!.end)}\tX\n`;
    },
  };
}

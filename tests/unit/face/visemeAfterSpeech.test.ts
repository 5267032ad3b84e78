// The README's render loop, `face.applyFaps(speech.update(deltaTime)); face.update(deltaTime)`, around the end of
// an utterance: SpeechFace's frame (SpeechOutputFrame) eases to rest, and a viseme set afterwards must show.
import { describe, expect, it } from 'vitest';
import { Mpeg4Face, SpeechOutputFrame, VISEME_PRESETS } from '../fap/faceEntry.ts';

/** The shipped default model's output FAPs (public/models/default.json `output.faps`). */
const DEFAULT_MODEL_FAPS = [
  3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 31, 32, 33, 34, 35, 36, 19, 20,
  21, 22, 48, 49, 50,
];
/** SpeechFace's default `restSeconds`. */
const REST_SECONDS = 0.08;

describe('a viseme after speech', () => {
  for (const frameRateHz of [30, 60, 144]) {
    it(`shows viseme aa's full jaw once an utterance has eased to rest (${frameRateHz} fps)`, async () => {
      const deltaTime = 1 / frameRateHz;
      const face = await Mpeg4Face.create({ idle: false });
      const speech = new SpeechOutputFrame(DEFAULT_MODEL_FAPS, REST_SECONDS);
      const showFrame = (): void => {
        face.applyFaps(speech.frame);
        face.update(deltaTime);
      };
      // One second of speech: the model's frames cover the present.
      for (let t = 0; t < 1; t += deltaTime) {
        speech.frame.values[3] = 420;
        speech.frame.values[5] = -380;
        speech.frame.values[12] = 90;
        speech.markModelDriven();
        showFrame();
      }
      expect(face.faps[3]).toBeCloseTo(420, 3);
      // The utterance ends; two seconds later the app shows a viseme.
      for (let t = 0; t < 2; t += deltaTime) {
        speech.easeToRest(deltaTime);
        showFrame();
      }
      face.setViseme('aa');
      speech.easeToRest(deltaTime);
      showFrame();
      expect(face.faps[3]).toBeCloseTo(VISEME_PRESETS[10]![3]!, 3);
      expect(face.faps[5]).toBeCloseTo(VISEME_PRESETS[10]![5]!, 3);
      face.dispose();
    });
  }

  it('lets speech override the viseme again when the next utterance starts', async () => {
    const face = await Mpeg4Face.create({ idle: false });
    const speech = new SpeechOutputFrame(DEFAULT_MODEL_FAPS, REST_SECONDS);
    face.setViseme('aa');
    speech.frame.values[3] = 150;
    speech.markModelDriven();
    face.applyFaps(speech.frame);
    face.update(1 / 60);
    expect(face.faps[3]).toBeCloseTo(150, 3);
    speech.reset(); // disconnect(): nothing drives, the viseme shows
    face.applyFaps(speech.frame);
    face.update(1 / 60);
    expect(face.faps[3]).toBeCloseTo(VISEME_PRESETS[10]![3]!, 3);
    face.dispose();
  });
});

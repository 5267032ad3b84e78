// FAP frames → the 15 Oculus / OpenXR viseme weights per frame (sil, PP, FF, ... U), JSON, for avatars and engines
// driven by visemes (Ready Player Me `viseme_*`, Oculus Lipsync, OVR). Weights 0..1 from FapToVisemes (the bounded
// least squares the avatar binding uses); sil is what the other 14 leave of 1.
import { FapToVisemes } from '../retarget/fapToVisemes.ts';
import { OCULUS_VISEMES } from '../retarget/nameConventions.ts';
import { jsonFramesHead, jsonItems, round, type FrameText, type FramesMeta } from './formatFrames.ts';

export function visemesJsonText(meta: FramesMeta): FrameText {
  // Oculus visemes 1-14 are MPEG-4 visemes 1-14, in the same order.
  const solver = new FapToVisemes(OCULUS_VISEMES.map((_, i) => i).slice(1));
  const items = jsonItems();
  return {
    get head() {
      return jsonFramesHead(meta, { units: 'weight 0..1', visemes: OCULUS_VISEMES });
    },
    rows: (frames) =>
      items(
        frames.map((frame) => {
          const weights = solver.solve(frame.values);
          const all = [solver.silence, ...weights].map((weight) => round(weight, 4));
          return JSON.stringify({ time: round(frame.time, 6), weights: all });
        }),
      ),
    tail: ']}\n',
  };
}

// `speechface bake IN [--avatar FACE.glb] --out TALKING.glb [--model M] [--idle]`: argument parsing and help, no
// side effects.
import { UsageError, walkArguments } from './parseArguments.ts';

export interface BakeArguments {
  command: 'bake';
  /** One audio or video file (what `analyze` reads). */
  input: string;
  /** A glTF binary avatar (ARKit-52, VRM or Oculus-viseme morph targets); undefined: the default MPEG-4 head. */
  avatar: string | undefined;
  /** The .glb written; the audio goes beside it as the same name with .wav. */
  out: string;
  /** Path of the sidecar NAME.json (or NAME.onnx); undefined: the shipped default. */
  model: string | undefined;
  /** Whether idle life (seeded blinks, saccades, head drift) is baked in with the speech. */
  idle: boolean;
}

export const BAKE_USAGE = `Usage: speechface bake IN [--avatar FACE.glb] --out TALKING.glb [--model MODEL.json] [--idle]

  Speech in, a glTF binary out: the face (the default MPEG-4 head, or your avatar) with one animation clip of the
  speech at the model's frame rate (25 frames/s for the shipped models): morph-target weights and the jaw, head and
  eye bones the face has. It plays in three.js's GLTFLoader (AnimationMixer) and imports into Blender (shape keys
  and an action). The audio is written beside it, TALKING.wav, to line up in the player or the video editor.

  IN        one audio or video file, read as "speechface analyze" reads it (WAV directly, the rest through ffmpeg)
  --avatar  a .glb with morph targets named as ARKit-52, VRM 1.0 / 0.x or Oculus visemes (head/jaw/eye bones
            are driven where found by name); default: the MPEG-4 head, whose FAP morph targets are named
            FAPn[+|-]_name (e.g. FAP4_lower_t_midlip) and whose jaw, head and eyes are bones
  --out     the .glb to write (required); the audio goes to the same path with .wav (a WAV input is copied as is)
  --model   a model sidecar (NAME.json next to NAME.onnx); default: the shipped default model
  --idle    bake idle life too (blinks, saccades, head drift; seeded, so the same every run); default: speech only

Example:
  npx speechface bake hello.wav --out hello-face.glb
  npx speechface bake interview.mp3 --avatar my-avatar.glb --out talking.glb    # also writes talking.wav`;

/** Parses what follows `bake` on the command line; bad usage throws UsageError. */
export function parseBakeArguments(rest: readonly string[]): BakeArguments | { command: 'help'; topic: 'bake' } {
  let input: string | undefined;
  let avatar: string | undefined;
  let out: string | undefined;
  let model: string | undefined;
  let idle = false;
  const help = walkArguments(rest, (flag, value, argument) => {
    if (flag === '--help' || flag === '-h') return true;
    else if (flag === '--avatar') avatar = value();
    else if (flag === '--out') out = value();
    else if (flag === '--model') model = value();
    else if (flag === '--idle') idle = true;
    else if (argument.startsWith('-')) throw new UsageError(`unknown option ${flag} for bake`);
    else if (input === undefined) input = argument;
    else throw new UsageError(`bake takes one input file (got "${input}" and "${argument}")`);
    return false;
  });
  if (help) return { command: 'help', topic: 'bake' };
  if (input === undefined) throw new UsageError('bake needs an input audio file');
  if (out === undefined) throw new UsageError('bake needs --out FILE.glb, the glTF binary to write');
  if (!/\.glb$/i.test(out)) throw new UsageError(`--out is "${out}"; bake writes a glTF binary: name it FILE.glb`);
  return { command: 'bake', input, avatar, out, model, idle };
}

/** `talking.glb` → `talking.wav`: where the audio of a bake goes. */
export function bakeAudioPath(out: string): string {
  return `${out.slice(0, -'.glb'.length)}.wav`;
}

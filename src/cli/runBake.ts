// `speechface bake`: one audio file → the face's animation of it as a .glb (three.js's GLTFExporter) and the audio
// as a .wav beside it. The default MPEG-4 head bakes as it renders: its FAP morph targets (one per driven FAP
// direction, named `FAPn[+|-]_name`) and its neck/head/jaw and eye bones; an avatar bakes through AvatarBinding,
// its own morph targets and the head/jaw/eye bones found in it.
import type { Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { encodeWav } from '../audio/wavFile.ts';
import { isSpeechFaceError, SpeechFaceError } from '../errors.ts';
import type { FapFrame } from '../fap/fapFrame.ts';
import { FAP_TABLE } from '../fap/fapTable.ts';
import { Mpeg4Face } from '../face/Mpeg4Face.ts';
import { analyzeBlocks } from '../inference/analyzeAudio.ts';
import type { LoadedModel } from '../inference/loadModel.ts';
import { AvatarBinding } from '../retarget/AvatarBinding.ts';
import { bakeAnimationClip, type BakeFace } from './bakeAnimation.ts';
import { bakeAudioPath, type BakeArguments } from './bakeArguments.ts';
import { exportGlb } from './bakeGlb.ts';
import { isWav } from './audioFormat.ts';
import { ProgressBar } from './progressBar.ts';
import { cliModelPath, fail, loadCliModel, openAudio, type CliIo } from './runCli.ts';

/** Runs a parsed `bake`; resolves with the exit code (0 written, 1 failed). */
export async function runBake(args: BakeArguments, io: CliIo): Promise<number> {
  let model: LoadedModel | undefined;
  let face: (BakeFace & { dispose(): void }) | undefined;
  try {
    // The avatar first: a bad one fails in a moment, before the audio is analysed.
    face = args.avatar === undefined ? await defaultHead(args.idle) : await avatarFace(io, args.avatar, args.idle);
    model = await loadCliModel(io, cliModelPath(io, args.model));
    const { frames, samples, sampleRateHz } = await analyzeWhole(io, model, args.input);
    const frameRateHz = model.sidecar.output.frameRateHz;
    const clip = bakeAnimationClip(face, frames, frameRateHz, 'speech');
    const audioPath = bakeAudioPath(args.out);
    clip.userData = { audio: baseName(audioPath), model: model.sidecar.name, frameRateHz };
    await io.writeFile(args.out, await exportGlb(face.root, [clip]));
    if (audioPath !== args.input) {
      const inputBytes = await io.readFile(args.input);
      await io.writeFile(audioPath, isWav(inputBytes, args.input) ? inputBytes : encodeWav(samples, sampleRateHz));
    }
    return 0;
  } catch (error) {
    return fail(io, error);
  } finally {
    face?.dispose();
    await model?.dispose();
  }
}

/** The default head, its morph targets named after their FAPs so that three.js and Blender show the names. */
async function defaultHead(idle: boolean): Promise<BakeFace & { dispose(): void }> {
  const face = await Mpeg4Face.create({ idle });
  const { mesh, targets } = face.rig;
  mesh.name = 'face'; // the head bone is 'head': one name per node, as glTF importers want
  // A new dictionary only: the rig keeps writing into the influences array it was built with.
  mesh.morphTargetDictionary = {};
  targets.forEach((target, i) => {
    const name = `${target.name}_${FAP_TABLE.find((entry) => entry.fap === target.fap)?.name ?? 'fap'}`;
    mesh.morphTargetDictionary![name] = i;
    for (const attributes of Object.values(mesh.geometry.morphAttributes)) attributes[i]!.name = name;
  });
  face.update(0);
  return { root: face, driver: face.driver, dispose: () => face.dispose() };
}

async function avatarFace(io: CliIo, path: string, idle: boolean): Promise<BakeFace & { dispose(): void }> {
  let bytes: Uint8Array;
  try {
    bytes = await io.readFile(path);
  } catch (error) {
    const reason = (error as { code?: string }).code === 'ENOENT' ? 'does not exist' : String(error);
    throw new SpeechFaceError('INVALID_OPTIONS', `--avatar ${path} ${reason}; give the path of a .glb avatar`);
  }
  let root: Object3D;
  let images = 0;
  try {
    const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
    const gltf = await new GLTFLoader().parseAsync(buffer, '');
    root = gltf.scene;
    images = ((gltf.parser.json as { images?: unknown[] }).images ?? []).length;
  } catch (error) {
    throw new SpeechFaceError(
      'INVALID_OPTIONS',
      `--avatar ${path} is not a glTF binary three.js's GLTFLoader reads (${error instanceof Error ? error.message : String(error)}); give a .glb file`,
      { cause: error },
    );
  }
  let binding: AvatarBinding;
  try {
    binding = AvatarBinding.fromObject(root, { idle });
  } catch (error) {
    if (isSpeechFaceError(error, 'NO_MORPH_TARGETS'))
      throw new SpeechFaceError('NO_MORPH_TARGETS', `--avatar ${path}: ${error.problem}`, { cause: error });
    throw error;
  }
  if (images > 0)
    io.stderr(
      `speechface: warning: ${path} has ${images} image(s); Node has no image decoder, so the baked .glb carries its geometry, materials and animation without textures\n`,
    );
  return { root, driver: binding, dispose: () => binding.dispose() };
}

/** The model frames of the whole input, and its samples (mono) for the WAV written beside the bake. */
async function analyzeWhole(
  io: CliIo,
  model: LoadedModel,
  path: string,
): Promise<{ frames: FapFrame[]; samples: Float32Array; sampleRateHz: number }> {
  const audio = await openAudio(io, path);
  try {
    const blocks: Float32Array[] = [];
    let sampleCount = 0;
    async function* kept(): AsyncGenerator<Float32Array> {
      for await (const block of audio.blocks) {
        blocks.push(block.slice());
        sampleCount += block.length;
        yield block;
      }
    }
    const progress = new ProgressBar(io.stderr, io.stderrIsTerminal === true, audio.seconds, path);
    const frames: FapFrame[] = [];
    try {
      const options = { ...io.analyzeOptions, label: path };
      for await (const batch of analyzeBlocks(model, kept(), audio.sampleRateHz, options)) {
        frames.push(...batch);
        progress.update(sampleCount / audio.sampleRateHz);
      }
    } finally {
      progress.finish();
    }
    const samples = new Float32Array(sampleCount);
    let offset = 0;
    for (const block of blocks) {
      samples.set(block, offset);
      offset += block.length;
    }
    return { frames, samples, sampleRateHz: audio.sampleRateHz };
  } finally {
    await audio.close();
  }
}

function baseName(path: string): string {
  return path.slice(Math.max(path.lastIndexOf('/'), path.lastIndexOf('\\')) + 1);
}

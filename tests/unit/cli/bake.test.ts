import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, existsSync } from 'node:fs';
import { readFile, writeFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import {
  AnimationMixer,
  BoxGeometry,
  Mesh,
  MeshStandardMaterial,
  Quaternion,
  type AnimationClip,
  type Object3D,
} from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { createNodeIo } from '../../../bin/nodeIo.mjs';
import { decodeWav } from '../../../src/audio/wavFile.ts';
import { exportGlb } from '../../../src/cli/bakeGlb.ts';
import { runCli } from '../../../src/cli/runCli.ts';
import { jawAngleForChinDrop } from '../../../src/face/faceRig.ts';
import { Mpeg4Face } from '../../../src/face/Mpeg4Face.ts';
import { analyzeAudio } from '../../../src/inference/analyzeAudio.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { AvatarBinding } from '../../../src/retarget/AvatarBinding.ts';
import type { ModelFrame } from '../../../src/inference/fapStream.ts';
import { captureIo } from './captureIo.ts';

const folder = mkdtempSync(join(tmpdir(), 'speechface-bake-'));
const root = new URL('../../../', import.meta.url).pathname;
// The shipped, trained default model (25 frames/s, drives the lips, jaw and head) on a real GRID s1 clip.
const MODEL = join(root, 'public/models/default.json');
const GRID_WAV = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s.wav');
const ARKIT_AVATAR = join(root, 'public/avatars/arkit-face.glb');
/** The glb stores keyframe times and values as float32: what a round trip through it may change. */
const FLOAT32_TOLERANCE = 1e-6;

const capture = () => captureIo(MODEL);

async function loadGlb(path: string): Promise<{ scene: Object3D; animations: AnimationClip[] }> {
  const bytes = readFileSync(path);
  return new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
}

/** The same clip analysed as `analyze` does it: the frames a bake must show. */
async function referenceFrames(): Promise<ModelFrame[]> {
  const model = await loadModel({
    sidecar: JSON.parse(await readFile(MODEL, 'utf8')),
    onnx: await readFile(MODEL.replace('.json', '.onnx')),
  });
  const { samples, sampleRateHz } = decodeWav(await readFile(GRID_WAV));
  const frames = await analyzeAudio(model, samples, sampleRateHz);
  await model.dispose();
  return frames;
}

/** `[frames, size]` of a track, keyframe k at `values[k * size ...]`. */
function keyframe(values: ArrayLike<number>, size: number, k: number): number[] {
  return Array.from({ length: size }, (_, i) => values[k * size + i]!);
}

describe('speechface bake', () => {
  let frames: ModelFrame[];
  let head: { scene: Object3D; animations: AnimationClip[] };
  let avatar: { scene: Object3D; animations: AnimationClip[] };
  const headOut = join(folder, 'talking.glb');
  const avatarOut = join(folder, 'talking-arkit.glb');

  beforeAll(async () => {
    frames = await referenceFrames();
    const io = capture();
    expect(await runCli(['bake', GRID_WAV, '--out', headOut], io)).toBe(0);
    expect(await runCli(['bake', GRID_WAV, '--avatar', ARKIT_AVATAR, '--out', avatarOut], io)).toBe(0);
    expect(io.err).toBe('');
    head = await loadGlb(headOut);
    avatar = await loadGlb(avatarOut);
  }, 120_000); // two bakes and a reference analysis: onnxruntime-web starts, seconds on a loaded machine

  it("writes one clip whose keyframes are the model's frames, at k / 25 s", () => {
    expect(head.animations.map((clip) => clip.name)).toEqual(['speech']);
    const tracks = head.animations[0]!.tracks;
    expect(tracks.length).toBeGreaterThan(0);
    for (const track of tracks) {
      expect(track.times.length).toBe(frames.length); // 3 s at 25 frames/s: 75
      track.times.forEach((time, k) => expect(Math.abs(time - k / 25)).toBeLessThan(FLOAT32_TOLERANCE));
    }
  });

  it('names the default head FAP morph targets after their FAPs and animates every primitive of the head mesh', () => {
    const primitives: Mesh[] = [];
    head.scene.getObjectByName('face')!.traverse((object) => {
      if ((object as Mesh).isMesh) primitives.push(object as Mesh);
    });
    expect(primitives.length).toBeGreaterThan(1); // one per material slot
    expect(Object.keys(primitives[0]!.morphTargetDictionary!)).toContain('FAP4_lower_t_midlip');
    expect(Object.keys(primitives[0]!.morphTargetDictionary!)).toContain('FAP19+_close_t_l_eyelid');
    const morphTracks = head.animations[0]!.tracks.filter((track) => track.name.endsWith('.morphTargetInfluences'));
    expect(morphTracks.map((track) => track.name).sort()).toEqual(
      primitives.map((mesh) => `${mesh.name}.morphTargetInfluences`).sort(),
    );
  });

  it("plays in three.js: an AnimationMixer at frame k's time shows frame k's weights and jaw", () => {
    const mixer = new AnimationMixer(head.scene);
    mixer.clipAction(head.animations[0]!).play();
    const tracks = head.animations[0]!.tracks;
    const morphs = tracks.find((track) => track.name.endsWith('.morphTargetInfluences'))!;
    const mesh = head.scene.getObjectByName(morphs.name.slice(0, -'.morphTargetInfluences'.length)) as Mesh;
    const jawTrack = tracks.find((track) => track.name === 'jaw.quaternion')!;
    const size = mesh.morphTargetInfluences!.length;
    for (const k of [10, 40, 60]) {
      mixer.setTime(k / 25);
      keyframe(morphs.values, size, k).forEach((weight, i) =>
        expect(Math.abs(mesh.morphTargetInfluences![i]! - weight)).toBeLessThan(1e-5),
      );
      const jaw = head.scene.getObjectByName('jaw')!.quaternion.toArray();
      keyframe(jawTrack.values, 4, k).forEach((value, i) => expect(Math.abs(jaw[i]! - value)).toBeLessThan(1e-5));
    }
  });

  it("gives the default head's morph weights and jaw and head bones as the face shows the same frames", async () => {
    // The reference: a default head driven frame by frame as a page would drive it (idle off, as bake's default).
    const face = await Mpeg4Face.create({ idle: false });
    const targets = face.rig.targets;
    const tracks = head.animations[0]!.tracks;
    const morphs = tracks.find((track) => track.name.endsWith('.morphTargetInfluences'))!;
    const jaw = tracks.find((track) => track.name === 'jaw.quaternion')!;
    const headBone = tracks.find((track) => track.name === 'head.quaternion')!;
    let worstWeight = 0;
    let worstJawRad = 0;
    let worstHead = 0;
    let worstJawFap = 0;
    frames.forEach((frame, k) => {
      face.applyFaps(frame.values);
      face.update(1 / 25);
      const weights = keyframe(morphs.values, targets.length, k);
      // Each FAP target's weight from the frame the face shows: its FAP's value (the target's sign of it) over the
      // value its offsets are baked at.
      weights.forEach((weight, i) => {
        const { fap, polarity, referenceValue } = targets[i]!;
        const value = face.faps[fap]!;
        const part =
          polarity === 'positive' ? Math.max(0, value) : polarity === 'negative' ? Math.min(0, value) : value;
        worstWeight = Math.max(worstWeight, Math.abs(weight - part / referenceValue));
      });
      // Speech drives the jaw unchanged by the face's layering and limits: the model's own FAP 3.
      worstJawFap = Math.max(worstJawFap, Math.abs(face.faps[3]! - frame.values[3]!));
      // The jaw's angle from the FAP stream itself: FAP 3 lowers the chin by FAP3 · MNS0 / 1024.
      const angle = jawAngleForChinDrop(face.rig.chinFromPivot, (face.faps[3]! * face.rig.fapuCm.MNS0) / 1024);
      const baked = new Quaternion().fromArray(keyframe(jaw.values, 4, k));
      // A rotation about +x only: angle 2·atan2(x, w) (well conditioned near 0, unlike acos(w) in float32).
      worstJawRad = Math.max(worstJawRad, Math.abs(2 * Math.atan2(baked.x, baked.w) - angle));
      const rest = face.rig.bones.head.quaternion.toArray();
      keyframe(headBone.values, 4, k).forEach((v, i) => (worstHead = Math.max(worstHead, Math.abs(v - rest[i]!))));
    });
    face.dispose();
    expect(worstWeight).toBeLessThan(FLOAT32_TOLERANCE);
    expect(worstJawRad).toBeLessThan(1e-5);
    expect(worstJawFap).toBeLessThan(1e-3);
    expect(worstHead).toBeLessThan(FLOAT32_TOLERANCE);
    // The speech moves it: the jaw opens by more than a degree somewhere in the clip.
    expect(Math.max(...frames.map((frame) => frame.values[3]!))).toBeGreaterThan(50);
  });

  it("gives an ARKit avatar's morph weights as AvatarBinding sets them for the same frames", async () => {
    const reference = await loadGlb(ARKIT_AVATAR);
    const binding = AvatarBinding.fromObject(reference.scene, { idle: false });
    const tracks = avatar.animations[0]!.tracks.filter((track) => track.name.endsWith('.morphTargetInfluences'));
    expect(tracks.length).toBeGreaterThan(0);
    let worst = 0;
    let moved = 0;
    frames.forEach((frame, k) => {
      binding.applyFaps(frame.values);
      binding.update(1 / 25);
      for (const track of tracks) {
        const mesh = avatar.scene.getObjectByName(track.name.slice(0, -'.morphTargetInfluences'.length)) as Mesh;
        const dictionary = mesh.morphTargetDictionary!;
        const size = mesh.morphTargetInfluences!.length;
        for (const [name, weight] of Object.entries(binding.weights)) {
          const index = dictionary[name];
          if (index === undefined) continue;
          const baked = track.values[k * size + index]!;
          worst = Math.max(worst, Math.abs(baked - weight));
          if (name === 'jawOpen' && baked > 0.05) moved += 1;
        }
      }
    });
    binding.dispose();
    expect(worst).toBeLessThan(FLOAT32_TOLERANCE);
    expect(moved).toBeGreaterThan(5); // frames with the jaw visibly open
  });

  it('writes the audio beside the glb: a WAV input is copied unchanged', () => {
    expect(readFileSync(join(folder, 'talking.wav')).equals(readFileSync(GRID_WAV))).toBe(true);
    expect(existsSync(join(folder, 'talking-arkit.wav'))).toBe(true);
  });

  it('writes the decoded audio as a 16-bit mono WAV beside the glb when the input is not a WAV (mp3 through ffmpeg)', async () => {
    const mp3 = join(folder, 'speech.mp3');
    execFileSync('ffmpeg', ['-v', 'error', '-y', '-i', GRID_WAV, mp3]);
    const io = createNodeIo();
    let err = '';
    io.stderr = (text) => void (err += text);
    const out = join(folder, 'from-mp3.glb');
    expect(await runCli(['bake', mp3, '--avatar', ARKIT_AVATAR, '--out', out], io)).toBe(0);
    expect(err).toBe('');
    const bytes = readFileSync(join(folder, 'from-mp3.wav'));
    expect([bytes.readUInt16LE(22), bytes.readUInt16LE(34)]).toEqual([1, 16]); // "fmt ": channels, bits per sample
    const wav = decodeWav(bytes);
    const original = decodeWav(readFileSync(GRID_WAV));
    expect(wav.sampleRateHz).toBe(original.sampleRateHz);
    // The mp3 decoder adds or drops up to a frame of 1152 samples at the ends.
    expect(Math.abs(wav.samples.length - original.samples.length)).toBeLessThan(1152 * 2);
    const clip = (await loadGlb(out)).animations[0]!;
    expect(Math.abs(clip.tracks[0]!.times.length - frames.length)).toBeLessThanOrEqual(2);
  });

  it('refuses a missing avatar file with INVALID_OPTIONS and its fix, writing nothing', async () => {
    const io = capture();
    const out = join(folder, 'missing.glb');
    expect(await runCli(['bake', GRID_WAV, '--avatar', join(folder, 'nope.glb'), '--out', out], io)).toBe(1);
    expect(io.err).toMatch(/^speechface: INVALID_OPTIONS: --avatar .*nope\.glb does not exist.*Fix: /);
    expect(existsSync(out)).toBe(false);
  });

  it('refuses an avatar without morph targets with NO_MORPH_TARGETS and its fix', async () => {
    const path = join(folder, 'box.glb');
    await writeFile(path, await exportGlb(new Mesh(new BoxGeometry(), new MeshStandardMaterial()), []));
    const io = capture();
    expect(await runCli(['bake', GRID_WAV, '--avatar', path, '--out', join(folder, 'box-out.glb')], io)).toBe(1);
    expect(io.err).toMatch(/NO_MORPH_TARGETS: --avatar .*box\.glb: found 0 morph targets.*Fix: pass a glTF scene/);
  });

  it('refuses a file that is not glTF as the avatar, naming it', async () => {
    const io = capture();
    expect(await runCli(['bake', GRID_WAV, '--avatar', GRID_WAV, '--out', join(folder, 'x.glb')], io)).toBe(1);
    expect(io.err).toMatch(/INVALID_OPTIONS: --avatar .*grid-s1-bbaf3s\.wav is not a glTF binary/);
  });

  it('exits 2 without --out or with an --out that is not .glb', async () => {
    expect(await runCli(['bake', GRID_WAV], capture())).toBe(2);
    const io = capture();
    expect(await runCli(['bake', GRID_WAV, '--out', join(folder, 'talking.gltf')], io)).toBe(2);
    expect(io.err).toContain('name it FILE.glb');
  });

  it('prints its help with an example', async () => {
    const io = capture();
    expect(await runCli(['bake', '--help'], io)).toBe(0);
    expect(io.out).toContain('Example:\n  npx speechface bake ');
  });

  it('leaves no FileReader behind after an export in Node', async () => {
    await exportGlb(new Mesh(new BoxGeometry()), []);
    expect((globalThis as { FileReader?: unknown }).FileReader).toBeUndefined();
  });
});

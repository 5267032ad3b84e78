// Speech frames → a three.js AnimationClip of what a face shows for them: every node whose position, rotation or
// scale moves (jaw, head and eye bones) and, per mesh, one track with all of its morph-target weights, as
// three.js's GLTFExporter wants them (`<uuid>.morphTargetInfluences`, one value per target and keyframe). The face
// is posed frame by frame through its FaceDriver, exactly as `update()` shows it, and the poses are recorded.
import {
  AnimationClip,
  NumberKeyframeTrack,
  QuaternionKeyframeTrack,
  VectorKeyframeTrack,
  type KeyframeTrack,
  type Mesh,
  type Object3D,
} from 'three';
import type { FaceDriver } from '../fap/faceDriver.ts';
import type { FapFrame } from '../fap/fapFrame.ts';

/** A pose component equal to its rest value within this is "not moved" (metres, quaternion units, weights). */
const REST_TOLERANCE = 1e-7;

/** One animatable property of one object: its rest value and, once it first moves, its value at every frame. */
interface Channel {
  readonly object: Object3D;
  readonly property: 'position' | 'quaternion' | 'scale' | 'morphTargetInfluences';
  readonly read: (into: Float32Array) => void;
  readonly write: (from: Float32Array) => void;
  readonly rest: Float32Array;
  readonly current: Float32Array;
  /** `[frames, size]` flattened, filled once the channel moves; null while it has stayed at rest. */
  keys: Float32Array | null;
}

/** What a bake drives: the face's core (`Mpeg4Face.driver` or an `AvatarBinding`) and the scene it poses. */
export interface BakeFace {
  readonly root: Object3D;
  readonly driver: Pick<FaceDriver, 'applyFaps' | 'update'>;
}

/**
 * Poses `face` at every frame (`applyFaps(frame)`, `update(1 / frameRateHz)`) and records what moved as one clip:
 * keyframe k at `k / frameRateHz` s. The scene is left at its rest pose (what it was before), so an exporter writes
 * the rest pose as the nodes' own transforms and weights.
 */
export function bakeAnimationClip(
  face: BakeFace,
  frames: readonly FapFrame[],
  frameRateHz: number,
  name = 'speech',
): AnimationClip {
  face.root.updateMatrixWorld(true);
  const channels = channelsOf(face.root);
  const deltaTime = 1 / frameRateHz;
  frames.forEach((frame, k) => {
    face.driver.applyFaps(frame.values);
    face.driver.update(deltaTime);
    for (const channel of channels) record(channel, k, frames.length);
  });
  for (const channel of channels) channel.write(channel.rest);
  face.root.updateMatrixWorld(true);
  const times = Float32Array.from(frames, (_, k) => k / frameRateHz);
  const tracks: KeyframeTrack[] = [];
  for (const channel of channels) {
    if (!channel.keys) continue;
    const trackName = `${channel.object.uuid}.${channel.property}`;
    if (channel.property === 'quaternion') tracks.push(new QuaternionKeyframeTrack(trackName, times, channel.keys));
    else if (channel.property === 'morphTargetInfluences')
      tracks.push(new NumberKeyframeTrack(trackName, times, channel.keys));
    else tracks.push(new VectorKeyframeTrack(trackName, times, channel.keys));
  }
  return new AnimationClip(name, frames.length === 0 ? 0 : times[times.length - 1]!, tracks);
}

function record(channel: Channel, frame: number, frameCount: number): void {
  channel.read(channel.current);
  const size = channel.current.length;
  if (!channel.keys) {
    if (channel.current.every((value, i) => Math.abs(value - channel.rest[i]!) <= REST_TOLERANCE)) return;
    channel.keys = new Float32Array(frameCount * size);
    for (let k = 0; k < frame; k++) channel.keys.set(channel.rest, k * size);
  }
  channel.keys.set(channel.current, frame * size);
}

function channelsOf(root: Object3D): Channel[] {
  const channels: Channel[] = [];
  const add = (
    object: Object3D,
    property: Channel['property'],
    size: number,
    read: Channel['read'],
    write: Channel['write'],
  ) => {
    const rest = new Float32Array(size);
    read(rest);
    channels.push({ object, property, read, write, rest, current: new Float32Array(size), keys: null });
  };
  root.traverse((object) => {
    add(
      object,
      'position',
      3,
      (into) => object.position.toArray(into),
      (from) => object.position.fromArray(from),
    );
    add(
      object,
      'quaternion',
      4,
      (into) => object.quaternion.toArray(into),
      (from) => object.quaternion.fromArray(from),
    );
    add(
      object,
      'scale',
      3,
      (into) => object.scale.toArray(into),
      (from) => object.scale.fromArray(from),
    );
    const influences = (object as Mesh).morphTargetInfluences;
    if ((object as Mesh).isMesh && influences && influences.length > 0) {
      add(
        object,
        'morphTargetInfluences',
        influences.length,
        (into) => into.set(influences),
        (from) => from.forEach((value, i) => (influences[i] = value)),
      );
    }
  });
  return channels;
}

// FAP frames → ARKit-52 weights in the CSV that Epic's Live Link Face app records, so Unreal's LiveLinkFaceImporter,
// the Blender / Maya / MotionBuilder Live Link Face importers and MetaHuman pipelines read our output as a take.
// Columns: Timecode, BlendShapeCount (61), the 52 shapes in Live Link Face's order (its PascalCase names of ARKit's
// blend shapes), then head and eye rotations. Weights come from FapToArkit (src/retarget/), 0..1.
import type { ModelFrame } from '../inference/fapStream.ts';
import type { ArkitBlendshape } from '../retarget/arkitShapes.ts';
import { FapToArkit } from '../retarget/fapToArkit.ts';
import { round, type FrameText } from './formatFrames.ts';

/** Live Link Face's blend-shape columns, in its order (ARKit's names with a capital first letter). */
export const LIVE_LINK_FACE_SHAPES = [
  'EyeBlinkLeft',
  'EyeLookDownLeft',
  'EyeLookInLeft',
  'EyeLookOutLeft',
  'EyeLookUpLeft',
  'EyeSquintLeft',
  'EyeWideLeft',
  'EyeBlinkRight',
  'EyeLookDownRight',
  'EyeLookInRight',
  'EyeLookOutRight',
  'EyeLookUpRight',
  'EyeSquintRight',
  'EyeWideRight',
  'JawForward',
  'JawRight',
  'JawLeft',
  'JawOpen',
  'MouthClose',
  'MouthFunnel',
  'MouthPucker',
  'MouthRight',
  'MouthLeft',
  'MouthSmileLeft',
  'MouthSmileRight',
  'MouthFrownLeft',
  'MouthFrownRight',
  'MouthDimpleLeft',
  'MouthDimpleRight',
  'MouthStretchLeft',
  'MouthStretchRight',
  'MouthRollLower',
  'MouthRollUpper',
  'MouthShrugLower',
  'MouthShrugUpper',
  'MouthPressLeft',
  'MouthPressRight',
  'MouthLowerDownLeft',
  'MouthLowerDownRight',
  'MouthUpperUpLeft',
  'MouthUpperUpRight',
  'BrowDownLeft',
  'BrowDownRight',
  'BrowInnerUp',
  'BrowOuterUpLeft',
  'BrowOuterUpRight',
  'CheekPuff',
  'CheekSquintLeft',
  'CheekSquintRight',
  'NoseSneerLeft',
  'NoseSneerRight',
  'TongueOut',
] as const;

/**
 * The rotation columns after the shapes, in radians, each with the FAP it comes from (FAP units of 1e-5 rad, the
 * FAP's sign) or null: rolling an eye is not a FAP, so the eye rolls are 0.
 */
export const LIVE_LINK_FACE_ROTATIONS = [
  ['HeadYaw', 49],
  ['HeadPitch', 48],
  ['HeadRoll', 50],
  ['LeftEyeYaw', 23],
  ['LeftEyePitch', 25],
  ['LeftEyeRoll', null],
  ['RightEyeYaw', 24],
  ['RightEyePitch', 26],
  ['RightEyeRoll', null],
] as const;

export const LIVE_LINK_FACE_COLUMNS = [
  'Timecode',
  'BlendShapeCount',
  ...LIVE_LINK_FACE_SHAPES,
  ...LIVE_LINK_FACE_ROTATIONS.map(([name]) => name),
] as const;

/** Live Link Face's frame rate for the timecode's frame field. */
const TIMECODE_FRAME_RATE_HZ = 60;
const FAP_ANGLE_UNIT_RAD = 1e-5;

const arkitName = (column: (typeof LIVE_LINK_FACE_SHAPES)[number]): ArkitBlendshape =>
  `${column[0]!.toLowerCase()}${column.slice(1)}` as ArkitBlendshape;
const ARKIT_COLUMNS: readonly ArkitBlendshape[] = LIVE_LINK_FACE_SHAPES.map(arkitName);

const pad = (value: number, digits = 2): string => String(value).padStart(digits, '0');

/** `HH:MM:SS:FF.fff` as Live Link Face writes it: FF the frame at 60 frames/s, .fff the fraction of that frame. */
export function liveLinkTimecode(seconds: number): string {
  const totalMilliframes = Math.round(seconds * TIMECODE_FRAME_RATE_HZ * 1000);
  const totalFrames = Math.floor(totalMilliframes / 1000);
  const wholeSeconds = Math.floor(totalFrames / TIMECODE_FRAME_RATE_HZ);
  const frame = totalFrames % TIMECODE_FRAME_RATE_HZ;
  const hours = Math.floor(wholeSeconds / 3600);
  const minutes = Math.floor(wholeSeconds / 60) % 60;
  return `${pad(hours)}:${pad(minutes)}:${pad(wholeSeconds % 60)}:${pad(frame)}.${pad(totalMilliframes % 1000, 3)}`;
}

export function liveLinkFaceCsvText(): FrameText {
  const retarget = new FapToArkit();
  const row = (frame: ModelFrame): string => {
    const weights = retarget.solve(frame.values);
    const rotations = LIVE_LINK_FACE_ROTATIONS.map(([, fap]) =>
      fap === null ? 0 : round(frame.values[fap]! * FAP_ANGLE_UNIT_RAD, 6),
    );
    const shapes = ARKIT_COLUMNS.map((name) => round(weights[name], 6));
    return `${[liveLinkTimecode(frame.time), LIVE_LINK_FACE_COLUMNS.length - 2, ...shapes, ...rotations].join(',')}\n`;
  };
  return {
    head: `${LIVE_LINK_FACE_COLUMNS.join(',')}\n`,
    rows: (frames) => frames.map(row).join(''),
    tail: '',
  };
}

export { Mpeg4Face, type Mpeg4FaceOptions } from './Mpeg4Face.ts';
export type { FieldSource } from './fapFields.ts';
export { createFaceLights } from './faceLights.ts';
export { DEFAULT_FACE_COLOURS, type FaceColours } from './faceMaterials.ts';
export type { Fapu0 } from './fapu.ts';
export type { FaceRig } from './faceRig.ts';
export { FDP_LANDMARK } from './canonicalFaceData.ts';

// The public entry of speechface: the API a user needs, listed one line each in docs/exports.md (a unit test keeps
// the two equal). DSP building blocks (features, resampling) are the `speechface/features` entry
// (src/featuresEntry.ts); everything else is internal: tests import its modules directly.
export { VERSION } from './version.ts';

// The runtime: SpeechFace, its sources and its one error type.
export {
  DEFAULT_RESUME_TIMEOUT_SECONDS,
  SPEECH_FACE_STATES,
  SpeechFace,
  type RuntimeLatency,
  type SpeechFaceEvents,
  type SpeechFaceOptions,
  type SpeechFaceState,
} from './speechface.ts';
export { SPEECHFACE_ERROR_FIXES, SpeechFaceError, isSpeechFaceError, type SpeechFaceErrorCode } from './errors.ts';
export { microphoneSource, type MicrophoneSource } from './sources/microphoneSource.ts';
export type { MicrophoneOptions } from './audio/microphone.ts';
export { mediaStreamSource, type MediaStreamSource } from './sources/mediaStreamSource.ts';
export { mediaElementSource, type MediaElementSource } from './sources/mediaElementSource.ts';
export { bufferSource, type SoundBufferSource } from './sources/bufferSource.ts';
export type { BufferAudio } from './audio/decodeAudio.ts';
export { pushSource, type PushSource } from './sources/pushSource.ts';
export type { SpeechSource } from './sources/speechSource.ts';
export type { SpeechActivityOptions } from './audio/speechActivity.ts';
export type { ModelChoice, ModelKind, ModelsByKind, ShippedModelName } from './inference/modelChoice.ts';

// Without a browser: a model, a whole signal, a WAV file.
import { analyzeAudio as analyzeWithSeams } from './inference/analyzeAudio.ts';
import type { ModelFrame } from './inference/fapStream.ts';
import {
  loadModel as loadWithSeams,
  type LoadModelOptions,
  type LoadedModel,
  type ModelInfo,
  type ModelSource,
} from './inference/loadModel.ts';
export type { LoadModelOptions, LoadedModel, ModelFrame, ModelInfo, ModelSource };
/** Loads a model (sidecar + ONNX); typed without the modules' test seams. See docs/api-runtime.md. */
export const loadModel: (source: ModelSource, options?: LoadModelOptions) => Promise<LoadedModel> = loadWithSeams;
/** All model frames of a whole mono signal at 8-96 kHz, times in s from its first sample (what the CLI runs). */
export const analyzeAudio: (model: LoadedModel, samples: Float32Array, sampleRateHz: number) => Promise<ModelFrame[]> =
  analyzeWithSeams;
export type { ModelSidecar } from './inference/sidecar.ts';
export { decodeWav, type DecodedWav } from './audio/wavFile.ts';

// The FAP vocabulary: frames, limits, visemes, expressions, presets, layering and the core that drives any face.
export { FAPU_NAMES, FAP_COUNT, FAP_TABLE, type FapDefinition, type FapuName } from './fap/fapTable.ts';
export {
  FAP_ANGLE_UNIT_RAD,
  createFapMask,
  createFapValues,
  fapDefinition,
  type DrivenFapFrame,
  type DrivenFaps,
  type FapFrame,
  type FapMask,
  type FapValues,
} from './fap/fapFrame.ts';
export { FAP_LIMITS, clampToFapLimits, constrainFaps, type LipClearance } from './fap/fapLimits.ts';
export { MIRRORED_FAP_PAIRS } from './fap/mirroredFapPairs.ts';
export { addPreset, presetValues, symmetric, type FapPreset } from './fap/fapPreset.ts';
export {
  VISEMES,
  VISEME_COUNT,
  VISEME_PRESETS,
  addVisemeBlend,
  visemeId,
  visemePreset,
  type VisemeName,
} from './fap/visemes.ts';
export {
  EXPRESSIONS,
  EXPRESSION_PRESETS,
  addExpressionBlend,
  expressionName,
  type ExpressionName,
} from './fap/expressions.ts';
export { IdleBehaviour, type IdleOptions } from './fap/idleBehaviour.ts';
export { FapLayers, type ExpressionState, type FapLayersOptions, type VisemeBlend } from './fap/fapLayers.ts';
export {
  DEFAULT_LIP_CLEARANCE,
  FaceDriver,
  type ComposedFaps,
  type FaceDriverOptions,
  type FaceTarget,
} from './fap/faceDriver.ts';

// The MPEG-4 face (three.js) and avatar retargeting.
export * from './face/index.ts';
export * from './retarget/index.ts';

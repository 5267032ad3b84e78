// The entry `speechface/element`: importing it registers `<speech-face>` (where there is a DOM). Listed in
// docs/exports.md with the other entries.
import { defineSpeechFaceElement } from './defineElement.ts';

export {
  SPEECH_FACE_ELEMENT_STATES,
  SpeechFaceElement,
  type SpeechFaceElementEventMap,
  type SpeechFaceElementOptions,
  type SpeechFaceElementState,
} from './SpeechFaceElement.ts';
export { SPEECH_FACE_TAG, defineSpeechFaceElement } from './defineElement.ts';
export { DEFAULT_LABEL, SPEECH_FACE_ATTRIBUTES } from './attributes.ts';
export type { ElementTts } from './ttsQueue.ts';
export type { GltfLoaderPluginFactory } from './avatarGltf.ts';
export { SpeechFaceError, isSpeechFaceError, type SpeechFaceErrorCode } from '../errors.ts';

defineSpeechFaceElement();

declare global {
  interface HTMLElementTagNameMap {
    'speech-face': import('./SpeechFaceElement.ts').SpeechFaceElement;
  }
}

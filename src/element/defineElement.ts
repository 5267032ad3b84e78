// Registers `<speech-face>`. Safe where there is no DOM (Node: nothing happens) and idempotent: a name already
// defined (by this class, or by another copy of the library) is left as it is.
import { SpeechFaceElement } from './SpeechFaceElement.ts';

export const SPEECH_FACE_TAG = 'speech-face';

/**
 * Defines the element under `tagName` (default `speech-face`); returns whether the name now means this class.
 * Another name gets its own subclass (a constructor may be registered once only).
 */
export function defineSpeechFaceElement(tagName: string = SPEECH_FACE_TAG): boolean {
  if (typeof customElements === 'undefined') return false;
  const existing = customElements.get(tagName);
  if (existing) return existing === SpeechFaceElement || existing.prototype instanceof SpeechFaceElement;
  customElements.define(tagName, tagName === SPEECH_FACE_TAG ? SpeechFaceElement : class extends SpeechFaceElement {});
  return true;
}

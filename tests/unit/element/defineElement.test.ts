import { afterEach, describe, expect, it, vi } from 'vitest';

/** A stand-in for the browser's CustomElementRegistry: define throws on a second definition, as the real one does. */
function fakeRegistry(): CustomElementRegistry {
  const names = new Map<string, CustomElementConstructor>();
  return {
    get: (name: string) => names.get(name),
    define: (name: string, constructor: CustomElementConstructor) => {
      if (names.has(name)) throw new Error(`NotSupportedError: ${name} is already defined`);
      if ([...names.values()].includes(constructor)) throw new Error('NotSupportedError: constructor already used');
      names.set(name, constructor);
    },
  } as unknown as CustomElementRegistry;
}

afterEach(() => {
  vi.unstubAllGlobals();
  vi.resetModules();
});

describe('speechface/element in Node', () => {
  it('imports without a DOM and defines nothing', async () => {
    expect(typeof HTMLElement).toBe('undefined');
    const entry = await import('../../../src/element/index.ts');
    expect(entry.defineSpeechFaceElement()).toBe(false);
    expect(entry.SPEECH_FACE_TAG).toBe('speech-face');
  });

  it('registers speech-face once, however often it is defined', async () => {
    const registry = fakeRegistry();
    vi.stubGlobal('customElements', registry);
    const entry = await import('../../../src/element/index.ts'); // importing defines it
    expect(registry.get('speech-face')).toBe(entry.SpeechFaceElement);
    expect(entry.defineSpeechFaceElement()).toBe(true);
    expect(entry.defineSpeechFaceElement('speech-face')).toBe(true);
  });

  it('defines another tag name with its own subclass', async () => {
    const registry = fakeRegistry();
    vi.stubGlobal('customElements', registry);
    const { SpeechFaceElement, defineSpeechFaceElement } = await import('../../../src/element/index.ts');
    expect(defineSpeechFaceElement('talking-head')).toBe(true);
    expect(registry.get('talking-head')!.prototype).toBeInstanceOf(SpeechFaceElement);
  });

  it('leaves a tag that another class holds alone', async () => {
    const registry = fakeRegistry();
    class Other {}
    registry.define('speech-face', Other as unknown as CustomElementConstructor);
    vi.stubGlobal('customElements', registry);
    const { defineSpeechFaceElement } = await import('../../../src/element/index.ts');
    expect(defineSpeechFaceElement()).toBe(false);
    expect(registry.get('speech-face')).toBe(Other);
  });
});

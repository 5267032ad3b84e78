// Which model each kind of source gets from `SpeechFaceOptions.model`: the shipped defaults, one model for all, one
// per kind, a shipped name; and which kind each source is.
import { describe, expect, it } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import {
  DEFAULT_MODEL_NAMES,
  SHIPPED_MODELS,
  resolveModelChoice,
  sameModelSource,
  type ShippedModels,
} from '../../../src/inference/modelChoice.ts';
import { bufferSource } from '../../../src/sources/bufferSource.ts';
import { mediaElementSource } from '../../../src/sources/mediaElementSource.ts';
import { mediaStreamSource } from '../../../src/sources/mediaStreamSource.ts';
import { microphoneSource } from '../../../src/sources/microphoneSource.ts';
import { pushSource } from '../../../src/sources/pushSource.ts';
import { modelKindOf, type SpeechSource } from '../../../src/sources/speechSource.ts';
import { thrown } from '../thrown.ts';

/** Two shipped models, one per kind, as the library ships them once `live` and `playback` are its defaults. */
const TWO_SHIPPED: ShippedModels = {
  names: ['live', 'playback', 'default'],
  defaults: { live: 'live', playback: 'playback' },
  source: (name) => ({ sidecarUrl: `https://lib.test/models/${name}.json` }),
};

describe('resolveModelChoice', () => {
  it('gives each kind its shipped default when no model is named', () => {
    expect(resolveModelChoice(undefined, TWO_SHIPPED)).toEqual({
      live: { sidecarUrl: 'https://lib.test/models/live.json' },
      playback: { sidecarUrl: 'https://lib.test/models/playback.json' },
    });
  });

  it('gives both kinds the one model named, as a URL string, a URL or a sources object', () => {
    const bytes = { sidecar: '{}', onnx: new Uint8Array(1) };
    const url = new URL('https://site.test/m.json');
    for (const model of ['/models/mine.json', url, { sidecarUrl: '/m.json', onnxUrl: '/m-1a2b.onnx' }, bytes]) {
      const resolved = resolveModelChoice(model, TWO_SHIPPED);
      expect(resolved.live).toBe(model);
      expect(resolved.playback).toBe(model);
    }
  });

  it('resolves a shipped name to its files next to the library, for both kinds', () => {
    expect(resolveModelChoice('default', TWO_SHIPPED)).toEqual({
      live: { sidecarUrl: 'https://lib.test/models/default.json' },
      playback: { sidecarUrl: 'https://lib.test/models/default.json' },
    });
  });

  it('takes one model per kind and gives a kind left out its shipped default', () => {
    expect(resolveModelChoice({ live: '/models/paper.json' }, TWO_SHIPPED)).toEqual({
      live: '/models/paper.json',
      playback: { sidecarUrl: 'https://lib.test/models/playback.json' },
    });
    expect(resolveModelChoice({ live: 'default', playback: '/p.json' }, TWO_SHIPPED)).toEqual({
      live: { sidecarUrl: 'https://lib.test/models/default.json' },
      playback: '/p.json',
    });
  });

  it('refuses an object that is neither one model nor one per kind, with INVALID_OPTIONS naming its keys', () => {
    const error = thrown(() => resolveModelChoice({ live: '/a.json', microphone: '/b.json' }, TWO_SHIPPED));
    expect(isSpeechFaceError(error, 'INVALID_OPTIONS')).toBe(true);
    expect(String(error)).toContain('["live","microphone"]');
    expect(
      isSpeechFaceError(
        thrown(() => resolveModelChoice({}, TWO_SHIPPED)),
        'INVALID_OPTIONS',
      ),
    ).toBe(true);
  });

  it('refuses a model of a kind that is not a model, with INVALID_OPTIONS naming the kind', () => {
    const error = thrown(() => resolveModelChoice({ playback: 42 }, TWO_SHIPPED));
    expect(isSpeechFaceError(error, 'INVALID_OPTIONS')).toBe(true);
    expect(String(error)).toContain('options.model.playback must be a sidecar URL');
    expect(
      isSpeechFaceError(
        thrown(() => resolveModelChoice(null, TWO_SHIPPED)),
        'INVALID_OPTIONS',
      ),
    ).toBe(true);
  });

  it("resolves the library's own defaults to files of public/models with literal URLs", () => {
    const resolved = resolveModelChoice(undefined, SHIPPED_MODELS);
    for (const kind of ['live', 'playback'] as const) {
      const source = resolved[kind] as { sidecarUrl: string; onnxUrl: string; streamingOnnxUrl: string };
      expect(source.sidecarUrl).toMatch(new RegExp(`/public/models/${DEFAULT_MODEL_NAMES[kind]}\\.json$`));
      expect(source.onnxUrl).toMatch(new RegExp(`/public/models/${DEFAULT_MODEL_NAMES[kind]}\\.onnx$`));
      expect(source.streamingOnnxUrl).toMatch(
        new RegExp(`/public/models/${DEFAULT_MODEL_NAMES[kind]}\\.streaming\\.onnx$`),
      );
    }
  });
});

describe('sameModelSource', () => {
  it('is true for the same URLs, so a model named for both kinds is loaded once', () => {
    expect(sameModelSource('/m.json', '/m.json')).toBe(true);
    expect(
      sameModelSource({ sidecarUrl: '/m.json', onnxUrl: '/m.onnx' }, { sidecarUrl: '/m.json', onnxUrl: '/m.onnx' }),
    ).toBe(true);
  });

  it('is false for other URLs, and for two byte sources that are not the same object', () => {
    expect(sameModelSource('/live.json', '/playback.json')).toBe(false);
    expect(sameModelSource({ sidecarUrl: '/m.json' }, { sidecarUrl: '/m.json', onnxUrl: '/x.onnx' })).toBe(false);
    const bytes = { sidecar: '{}', onnx: new Uint8Array(1) };
    expect(sameModelSource(bytes, { ...bytes })).toBe(false);
    expect(sameModelSource(bytes, bytes)).toBe(true);
  });
});

describe('modelKindOf', () => {
  const stream = { getAudioTracks: () => [{}] } as unknown as MediaStream;
  const element = { play: () => Promise.resolve() } as unknown as HTMLMediaElement;
  it.each([
    ['microphoneSource()', microphoneSource(), 'live'],
    ['mediaStreamSource(stream)', mediaStreamSource(stream), 'live'],
    ['mediaElementSource(element)', mediaElementSource(element), 'live'],
    ['bufferSource(url)', bufferSource('/hello.wav'), 'playback'],
    ['pushSource()', pushSource(), 'playback'],
  ] as [string, SpeechSource, string][])('%s is analysed with the %s model', (_label, source, kind) => {
    expect(modelKindOf(source)).toBe(kind);
  });
});

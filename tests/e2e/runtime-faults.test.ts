// Faults in real Chromium: broken model files, the microphone going away, the AudioContext suspended or
// interrupted from outside, listeners that throw, and sources or instances replaced while they are still opening.
// Each must end in a typed error or a clear event and state, never a hung page, a frozen face or a face that
// shows a sound nobody hears. Times are asserted from the audio clock, not the wall clock.
import { copyFileSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:http';
import type { AddressInfo } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { REPOSITORY_ROOT, launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';
import { openRuntimePage } from './runtimeTestPage.ts';

const SHIPPED_SIDECAR = join(REPOSITORY_ROOT, 'public/models/default.json');
const SHIPPED_ONNX = join(REPOSITORY_ROOT, 'public/models/default.onnx');

/** A folder of broken models: each `NAME.json` is the shipped default's sidecar, changed as its name says. */
function writeBrokenModels(): string {
  const folder = mkdtempSync(join(tmpdir(), 'speechface-broken-models-'));
  const sidecar = JSON.parse(readFileSync(SHIPPED_SIDECAR, 'utf8')) as Record<string, unknown>;
  const onnx = readFileSync(SHIPPED_ONNX);
  const write = (name: string, changes: Record<string, unknown>, onnxBytes?: Uint8Array) => {
    // Without the shipped sidecar's sequence and streaming models (docs/contract.md): each names its one broken
    // batch ONNX file.
    const broken = { ...sidecar, sequence: undefined, streaming: undefined, modelFile: `${name}.onnx`, ...changes };
    writeFileSync(join(folder, `${name}.json`), JSON.stringify(broken));
    if (onnxBytes) writeFileSync(join(folder, `${name}.onnx`), onnxBytes);
  };
  write('truncated', {}, onnx.subarray(0, Math.floor(onnx.length / 2)));
  write('empty', {}, new Uint8Array(0));
  write('not-onnx', {}, readFileSync(join(REPOSITORY_ROOT, 'public/samples/espeak-en-us.wav')));
  write('missing', {});
  // Another model's network under this sidecar: same input and output names, other shapes.
  write('other-network', {});
  copyFileSync(join(REPOSITORY_ROOT, 'public/models/paper.onnx'), join(folder, 'other-network.onnx'));
  write('format-version-2', { formatVersion: 2 }, onnx);
  return folder;
}

describe('faults in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  const modelUrl = servedPath(ENERGY_JAW_MODEL);
  const microphone = speechBetweenSilences(0.5);

  beforeAll(async () => {
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium({ fakeMicrophoneWav: microphone.path }));
    page = await openRuntimePage(browser, url);
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  describe('a broken model', () => {
    let folder: string;
    beforeAll(() => {
      folder = writeBrokenModels();
    });

    /** `SpeechFace.create` with the broken model NAME: the error's code and message, or 'resolved'. */
    function createBroken(name: string): Promise<{ code: string; message: string }> {
      return page.evaluate(
        async (sidecarUrl) => {
          const { SpeechFace, isSpeechFaceError } = window.speechface;
          try {
            const speech = await SpeechFace.create({ model: sidecarUrl, loadTimeoutSeconds: 20 });
            await speech.dispose();
            return { code: 'resolved', message: '' };
          } catch (error) {
            if (isSpeechFaceError(error)) return { code: error.code, message: error.message };
            return { code: 'untyped', message: String(error) };
          }
        },
        servedPath(join(folder, `${name}.json`)),
      );
    }
    const onnxUrl = (name: string) => `${url.replace(/\/$/, '')}${servedPath(join(folder, `${name}.onnx`))}`;
    const sidecarUrl = (name: string) => `${url.replace(/\/$/, '')}${servedPath(join(folder, `${name}.json`))}`;

    it.each(['truncated', 'empty', 'not-onnx', 'missing'])(
      'rejects an .onnx that is %s with MODEL_LOAD_FAILED naming its URL',
      async (name) => {
        const outcome = await createBroken(name);
        expect(outcome.code).toBe('MODEL_LOAD_FAILED');
        expect(outcome.message).toContain(onnxUrl(name));
        expect(outcome.message).toMatch(/Fix: /);
      },
    );

    it('rejects the network of another model under this sidecar with MODEL_INCOMPATIBLE at load, naming both', async () => {
      const outcome = await createBroken('other-network');
      expect(outcome.code).toBe('MODEL_INCOMPATIBLE');
      expect(outcome.message).toContain(onnxUrl('other-network'));
      expect(outcome.message).toMatch(/shape/);
      expect(outcome.message).toMatch(/Fix: /);
    });

    it('rejects a sidecar of another format version with MODEL_INCOMPATIBLE naming the sidecar and the field', async () => {
      const outcome = await createBroken('format-version-2');
      expect(outcome.code).toBe('MODEL_INCOMPATIBLE');
      expect(outcome.message).toContain(sidecarUrl('format-version-2'));
      expect(outcome.message).toContain('"formatVersion" is 2');
      expect(outcome.message).toMatch(/Fix: /);
    });

    it('leaves the page able to load and run a good model afterwards', async () => {
      const jaw = await page.evaluate(async (modelUrl) => {
        const speech = await window.speechface.SpeechFace.create({ model: modelUrl });
        const jaw = await window.renderLoop.maxJawOfBurst(speech);
        await speech.dispose();
        return jaw;
      }, modelUrl);
      expect(jaw).toBeGreaterThan(300);
    });
  });

  describe('the microphone or a stream going away', () => {
    it('reports an unplugged microphone (its track ends) as an error, sourceend and idle; connect works again', async () => {
      const outcome = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, microphoneSource } = window.speechface;
        const { renderFrames } = window.renderLoop;
        const { streams: opened, restore } = window.renderLoop.recordOpenedStreams();
        const speech = await SpeechFace.create({ model: modelUrl });
        const events: string[] = [];
        let frames = 0;
        speech.on('frame', () => (frames += 1));
        speech.on('statechange', ({ state }) => events.push(`state ${state}`));
        speech.on('sourceend', () => events.push('sourceend'));
        speech.on('error', (error) => events.push(`error ${error.code}`));
        await speech.connect(microphoneSource());
        await renderFrames(speech, { until: () => frames >= 10, maxTicks: 1200 });
        const framesBefore = frames;
        // Chromium fires 'ended' on a track whose device went away; stop() stands for the device's silence.
        const track = opened[0]!.getAudioTracks()[0]!;
        track.stop();
        track.dispatchEvent(new Event('ended'));
        const ended = await renderFrames(speech, { until: (tick) => tick.state === 'idle', maxTicks: 300 });
        const stateAfterEnd = speech.state;
        const eventsAfterEnd = [...events];
        const framesAtEnd = frames;
        await renderFrames(speech, { until: () => false, maxTicks: 30 });
        const framesWhileEnded = frames - framesAtEnd;
        await speech.connect(microphoneSource());
        const framesAtReconnect = frames;
        await renderFrames(speech, { until: () => frames >= framesAtReconnect + 10, maxTicks: 1200 });
        const result = {
          framesBefore,
          ticksToIdle: ended.length,
          stateAfterEnd,
          eventsAfterEnd,
          framesWhileEnded,
          framesAfterReconnect: frames - framesAtReconnect,
          stateAfterReconnect: speech.state,
          streamsOpened: opened.length,
        };
        await speech.dispose();
        restore();
        return result;
      }, modelUrl);
      expect(outcome.framesBefore).toBeGreaterThanOrEqual(10);
      expect(outcome.stateAfterEnd).toBe('idle');
      expect(outcome.eventsAfterEnd).toEqual(['state running', 'error NO_INPUT_DEVICE', 'state idle', 'sourceend']);
      expect(outcome.framesWhileEnded).toBe(0);
      expect(outcome.streamsOpened).toBe(2);
      expect(outcome.stateAfterReconnect).toBe('running');
      expect(outcome.framesAfterReconnect).toBeGreaterThanOrEqual(10);
    });

    it('ends a MediaStream source whose track is stopped (no event fires) with sourceend and idle', async () => {
      const outcome = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, mediaStreamSource } = window.speechface;
        const { renderFrames } = window.renderLoop;
        const speech = await SpeechFace.create({ model: modelUrl });
        const events: string[] = [];
        let frames = 0;
        speech.on('frame', () => (frames += 1));
        speech.on('statechange', ({ state }) => events.push(`state ${state}`));
        speech.on('sourceend', () => events.push('sourceend'));
        speech.on('error', (error) => events.push(`error ${error.code}`));
        const oscillator = speech.context.createOscillator();
        const destination = speech.context.createMediaStreamDestination();
        oscillator.connect(destination);
        oscillator.start();
        await speech.connect(mediaStreamSource(destination.stream));
        await renderFrames(speech, { until: () => frames >= 10, maxTicks: 1200 });
        destination.stream.getAudioTracks()[0]!.stop(); // a track stopped by its owner fires no 'ended'
        await renderFrames(speech, { until: (tick) => tick.state === 'idle', maxTicks: 300 });
        const result = { state: speech.state, events: [...events] }; // a copy: dispose() adds 'state disposed'
        oscillator.stop();
        await speech.dispose();
        return result;
      }, modelUrl);
      expect(outcome.state).toBe('idle');
      expect(outcome.events).toEqual(['state running', 'state idle', 'sourceend']);
    });
  });

  describe('the AudioContext suspended from outside', () => {
    it('reports suspended, rests the face while the sound is paused, and resumes in sync', async () => {
      const record = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, bufferSource } = window.speechface;
        const { renderFrames, squareBursts } = window.renderLoop;
        const speech = await SpeechFace.create({ model: modelUrl });
        const states: string[] = [];
        speech.on('statechange', ({ state }) => states.push(state));
        const frames: { time: number; jaw: number }[] = [];
        speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3]! }));
        let ended = false;
        speech.on('sourceend', () => (ended = true));
        await speech.connect(bufferSource(squareBursts(speech.context, [[3, 0.5]])));
        // Play, until the face shows the sound open-mouthed; then suspend as an app or the OS would.
        const playing = await renderFrames(speech, {
          until: (tick) => tick.jaw > 300,
          maxTicks: 1200,
          deltaTime: 1 / 60,
        });
        await speech.context.suspend();
        const suspendedAt = speech.context.currentTime;
        // 60 ticks of 1/60 s while suspended: the face eases to rest with restSeconds (0.08 s).
        const paused = await renderFrames(speech, { until: () => false, maxTicks: 60, deltaTime: 1 / 60 });
        await speech.resume();
        const resumed = await renderFrames(speech, { until: () => ended, maxTicks: 1200, deltaTime: 1 / 60 });
        const result = { states: [...states], frames, playing, paused, resumed, suspendedAt };
        await speech.dispose();
        return result;
      }, modelUrl);
      expect(record.states).toEqual(['running', 'suspended', 'running']);
      expect(record.paused.every((tick) => tick.state === 'suspended')).toBe(true);
      // The sound stopped at suspendedAt: the face neither runs ahead of it nor keeps showing it.
      for (const tick of record.paused) expect(tick.displayTime).toBeLessThanOrEqual(record.suspendedAt + 1e-6);
      expect(record.paused[record.paused.length - 1]!.jaw).toBeLessThan(1);
      // Resumed: the display clock goes on from where the sound paused (no jump back), and the face follows the sound.
      const firstResumed = record.resumed[0]!;
      expect(firstResumed.displayTime).toBeGreaterThan(record.suspendedAt - 0.1);
      expect(record.resumed.some((tick) => tick.jaw > 300)).toBe(true);
      const shown = [...record.playing, ...record.paused, ...record.resumed].map((tick) => tick.displayTime);
      shown.slice(1).forEach((time, n) => expect(time).toBeGreaterThanOrEqual(shown[n]!)); // update() holds over jitter
      // Every model frame of the 3 s buffer was emitted once, in order.
      expect(record.frames.length).toBeGreaterThanOrEqual(3 * 25 - 2);
      record.frames.slice(1).forEach((frame, n) => expect(frame.time).toBeCloseTo(record.frames[n]!.time + 0.04, 6));
    });

    it('reports an interrupted context (Safari: a call, Siri) as suspended, and running again after', async () => {
      const states = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, pushSource } = window.speechface;
        const speech = await SpeechFace.create({ model: modelUrl });
        const states: string[] = [];
        speech.on('statechange', ({ state }) => states.push(state));
        await speech.connect(pushSource());
        // Chromium has no 'interrupted' state: this context says it is interrupted, as WebKit's does.
        Object.defineProperty(speech.context, 'state', { configurable: true, get: () => 'interrupted' });
        speech.context.dispatchEvent(new Event('statechange'));
        const during = speech.state;
        delete (speech.context as { state?: unknown }).state;
        speech.context.dispatchEvent(new Event('statechange'));
        const result = [...states, `during: ${during}`];
        await speech.dispose();
        return result;
      }, modelUrl);
      expect(states).toEqual(['running', 'suspended', 'running', 'during: suspended']);
    });
  });

  describe('listeners, and calls that overlap', () => {
    it('keeps update() and the other listeners going when a listener throws, and reports LISTENER_FAILED', async () => {
      const outcome = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, bufferSource } = window.speechface;
        const { renderFrames, squareBursts } = window.renderLoop;
        const speech = await SpeechFace.create({ model: modelUrl });
        const reported: string[] = [];
        speech.on('error', (error) => reported.push(error.message));
        speech.on('frame', () => {
          throw new Error('a frame listener bug');
        });
        speech.on('statechange', () => {
          throw new Error('a statechange listener bug');
        });
        let seen = 0;
        speech.on('frame', () => (seen += 1));
        let ended = false;
        speech.on('sourceend', () => (ended = true));
        let connectOutcome = 'resolved';
        await speech
          .connect(bufferSource(squareBursts(speech.context, [[1, 0.5]])))
          .catch((error: unknown) => (connectOutcome = String(error)));
        let updateError = '';
        try {
          await renderFrames(speech, { until: () => ended, maxTicks: 1200 });
        } catch (error) {
          updateError = String(error);
        }
        const result = { connectOutcome, updateError, seen, state: speech.state, reported: [...new Set(reported)] };
        await speech.dispose().catch(() => undefined);
        return result;
      }, modelUrl);
      expect(outcome.connectOutcome).toBe('resolved');
      expect(outcome.updateError).toBe('');
      expect(outcome.state).toBe('running');
      expect(outcome.seen).toBeGreaterThanOrEqual(25 - 2); // every frame of the 1 s buffer reached the second listener
      expect(outcome.reported).toHaveLength(2);
      expect(outcome.reported[0]).toMatch(/^LISTENER_FAILED: .*a statechange listener bug.*Fix: /);
      expect(outcome.reported[1]).toMatch(/^LISTENER_FAILED: .*a frame listener bug.*Fix: /);
    });

    it('lets the last connect() win while an earlier one is still opening: nothing of the earlier source shows', async () => {
      const outcome = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, bufferSource, microphoneSource, pushSource } = window.speechface;
        const { renderFrames, squareBursts } = window.renderLoop;
        const { streams: opened, restore } = window.renderLoop.recordOpenedStreams();
        const speech = await SpeechFace.create({ model: modelUrl });
        let frames = 0;
        speech.on('frame', () => (frames += 1));
        const loud = squareBursts(speech.context, [[4, 0.5]]);
        // Two sources still opening (a buffer being analysed, a microphone being opened), then a push source.
        const first = speech.connect(bufferSource(loud)).then(
          () => 'resolved',
          (error: unknown) => String(error),
        );
        const second = speech.connect(microphoneSource()).then(
          () => 'resolved',
          (error: unknown) => String(error),
        );
        const tts = pushSource();
        await speech.connect(tts);
        const outcomes = [await first, await second];
        const ticks = await renderFrames(speech, { until: () => false, maxTicks: 60 });
        const result = {
          outcomes,
          state: speech.state,
          frames,
          maxJaw: Math.max(...ticks.map((tick) => tick.jaw)),
          microphoneTracks: opened.flatMap((stream) => stream.getTracks().map((track) => track.readyState)),
        };
        await speech.dispose();
        restore();
        return result;
      }, modelUrl);
      expect(outcome.outcomes).toEqual(['resolved', 'resolved']);
      expect(outcome.state).toBe('running');
      expect(outcome.frames).toBe(0);
      expect(outcome.maxJaw).toBeLessThan(1);
      expect(outcome.microphoneTracks.every((state) => state === 'ended')).toBe(true);
    });

    it('settles a connect() that dispose() overtook, and plays nothing of it', async () => {
      const outcome = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, bufferSource, isSpeechFaceError } = window.speechface;
        const { squareBursts } = window.renderLoop;
        const context = new AudioContext(); // shared: dispose() leaves it open, so a late start would be heard
        const speech = await SpeechFace.create({ model: modelUrl, audioContext: context });
        const startsBefore = window.scheduledStarts.length;
        const connecting = speech.connect(bufferSource(squareBursts(context, [[4, 0.5]]))).then(
          () => 'resolved',
          (error: unknown) => (isSpeechFaceError(error) ? error.code : `untyped: ${String(error)}`),
        );
        await speech.dispose();
        const outcome = await connecting;
        const result = { outcome, state: speech.state, starts: window.scheduledStarts.length - startsBefore };
        await context.close();
        return result;
      }, modelUrl);
      expect(['resolved', 'INVALID_STATE']).toContain(outcome.outcome);
      expect(outcome.state).toBe('disposed');
      expect(outcome.starts).toBe(0);
    });

    it('rejects create() with INVALID_STATE as soon as its signal aborts, while the model is still downloading', async () => {
      // The .onnx comes from a server that sends its headers and then nothing: only the abort can end create().
      const stall = createServer((request, response) => {
        response.writeHead(200, { 'access-control-allow-origin': '*', 'content-length': '1000000' }).write('\0');
      });
      await new Promise<void>((resolve) => stall.listen(0, '127.0.0.1', resolve));
      try {
        const folder = mkdtempSync(join(tmpdir(), 'speechface-stalled-model-'));
        const sidecar = JSON.parse(readFileSync(ENERGY_JAW_MODEL, 'utf8')) as Record<string, unknown>;
        const onnxUrl = `http://127.0.0.1:${(stall.address() as AddressInfo).port}/stalled.onnx`;
        writeFileSync(join(folder, 'stalled.json'), JSON.stringify({ ...sidecar, modelFile: onnxUrl }));
        const outcome = await page.evaluate(
          async (sidecarUrl) => {
            const { SpeechFace, isSpeechFaceError } = window.speechface;
            const { pause } = window.renderLoop;
            const controller = new AbortController();
            const creating = SpeechFace.create({
              model: sidecarUrl,
              loadTimeoutSeconds: Infinity,
              signal: controller.signal,
            }).then(
              () => 'resolved',
              (error: unknown) => (isSpeechFaceError(error) ? error.code : `untyped: ${String(error)}`),
            );
            await pause(300); // the sidecar has arrived, the .onnx is on its way
            controller.abort(); // the component that asked for the face went away
            return Promise.race([creating, pause(10_000).then(() => 'still pending 10 s after abort')]);
          },
          servedPath(join(folder, 'stalled.json')),
        );
        expect(outcome).toBe('INVALID_STATE');
      } finally {
        stall.closeAllConnections();
        await new Promise((resolve) => stall.close(resolve));
      }
    });

    it('creates and runs one SpeechFace while another is disposed during its create()', async () => {
      const jaw = await page.evaluate(async (modelUrl) => {
        const { SpeechFace } = window.speechface;
        const first = await SpeechFace.create({ model: modelUrl });
        const creating = SpeechFace.create({ model: modelUrl });
        await first.dispose(); // releases its onnxruntime session while the second one is being opened
        const speech = await creating;
        const jaw = await window.renderLoop.maxJawOfBurst(speech);
        await speech.dispose();
        return jaw;
      }, modelUrl);
      expect(jaw).toBeGreaterThan(300);
    });
  });

  // Headless Chromium keeps every page visible and ignores DevTools' Page.setWebLifecycleState (checked with
  // Chromium 156: timers and animation frames run on), so these tests make what a hidden tab does to the library
  // happen directly: no animation frames (the render loop stops), a TTS feed whose timers did not run, and a main
  // thread that did not run at all (a frozen or badly throttled page) while the audio thread went on.
  describe('the tab hidden and shown again', () => {
    /** FAP 3 of the model frames, linearly interpolated at `time` as the face does; undefined outside them. */
    const jawAt = (frames: readonly { time: number; jaw: number }[], time: number): number | undefined => {
      const next = frames.findIndex((frame) => frame.time > time);
      if (next <= 0) return undefined;
      const [a, b] = [frames[next - 1]!, frames[next]!];
      return a.jaw + ((b.jaw - a.jaw) * (time - a.time)) / (b.time - a.time);
    };

    it('shows the sound being heard at the first frame after the render loop stopped, then keeps in sync', async () => {
      const record = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, bufferSource } = window.speechface;
        const { pause, renderFrames, squareBursts } = window.renderLoop;
        const speech = await SpeechFace.create({ model: modelUrl });
        const frames: { time: number; jaw: number }[] = [];
        speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3]! }));
        let ended = false;
        speech.on('sourceend', () => (ended = true));
        const pattern: [number, number][] = [];
        for (let k = 0; k < 5; k += 1) pattern.push([0.4, 0.5], [0.4, 0]);
        await speech.connect(bufferSource(squareBursts(speech.context, pattern)));
        const before = await renderFrames(speech, { until: (_, ticks) => ticks.length >= 40, maxTicks: 40 });
        const hiddenAt = speech.context.currentTime;
        await pause(1500); // hidden: no animation frames, no update()
        const shownAt = speech.context.currentTime;
        const after = await renderFrames(speech, { until: () => ended, maxTicks: 1200 });
        await speech.dispose();
        return { frames, before, after, hiddenAt, shownAt };
      }, modelUrl);
      expect(record.shownAt - record.hiddenAt).toBeGreaterThan(1); // the sound went on while nothing rendered
      const firstAfter = record.after[0]!;
      expect(firstAfter.displayTime).toBeGreaterThan(record.shownAt - 0.2); // no replay of what was missed
      // Every tick, before and after, shows exactly the model's face at the instant being heard.
      for (const tick of [...record.before, ...record.after]) {
        const expected = jawAt(record.frames, tick.displayTime);
        if (expected !== undefined) expect(Math.abs(tick.jaw - expected)).toBeLessThan(0.5);
      }
      // The display clock keeps the same place against the audio clock: no drift from the pause.
      const lag = (ticks: typeof record.before) =>
        ticks.reduce((sum, tick) => sum + tick.contextTime - tick.displayTime, 0) / ticks.length;
      expect(Math.abs(lag(record.after) - lag(record.before))).toBeLessThan(0.05);
      // Frames passed while hidden were emitted at the first update after, once each, in order.
      expect(record.frames.length).toBeGreaterThanOrEqual(4 * 25 - 2);
      record.frames.slice(1).forEach((frame, n) => expect(frame.time).toBeCloseTo(record.frames[n]!.time + 0.04, 6));
    });

    it('starts a TTS feed that paused (its timers throttled) as a new utterance whose frames are placed where it plays', async () => {
      const record = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, pushSource } = window.speechface;
        const { pause, renderFrames, squareBursts } = window.renderLoop;
        const speech = await SpeechFace.create({ model: modelUrl });
        const frames: { time: number; index: number; jaw: number }[] = [];
        speech.on('frame', (frame) => frames.push({ time: frame.time, index: frame.index, jaw: frame.values[3]! }));
        const tts = pushSource();
        await speech.connect(tts);
        const burst = squareBursts(new OfflineAudioContext(1, 1, 24000), [[1, 0.5]]).getChannelData(0);
        const startsBefore = window.scheduledStarts.length;
        const pushUtterance = async () => {
          for (let i = 0; i < burst.length; i += 2400) await tts.append(burst.slice(i, i + 2400), 24000);
        };
        await pushUtterance();
        const firstStarts = window.scheduledStarts.slice(startsBefore).map((start) => start.when);
        const played = await renderFrames(speech, { until: () => tts.queuedSeconds === 0, maxTicks: 1200 });
        await pause(1000); // the feed's timers did not run: the queue ran dry
        const gap = await renderFrames(speech, {
          until: (_, ticks) => ticks.length >= 30,
          maxTicks: 30,
          deltaTime: 1 / 60,
        });
        const secondFrom = window.scheduledStarts.length;
        await pushUtterance();
        await tts.flush();
        const secondStarts = window.scheduledStarts.slice(secondFrom).map((start) => start.when);
        const resumed = await renderFrames(speech, { until: () => tts.queuedSeconds === 0, maxTicks: 1200 });
        await speech.dispose();
        return { frames, firstStarts, secondStarts, played, gap, resumed };
      }, modelUrl);
      // Chunks of one utterance play back to back: each starts where the one before ends (100 ms).
      for (const starts of [record.firstStarts, record.secondStarts])
        starts.slice(1).forEach((when, n) => expect(when - starts[n]!).toBeCloseTo(0.1, 9));
      const utterances = [record.firstStarts[0]!, record.secondStarts[0]!];
      expect(utterances[1]! - utterances[0]!).toBeGreaterThan(2);
      // Each utterance's frames start at the context time its first sample plays, one model frame apart.
      for (const start of utterances) {
        const own = record.frames.filter((frame) => frame.time >= start - 1e-9 && frame.time < start + 1.2);
        expect(own[0]!.index).toBe(0);
        expect(own[0]!.time).toBeCloseTo(start, 9);
        own.forEach((frame, n) => expect(frame.time).toBeCloseTo(start + n * 0.04, 9));
        expect(own.length).toBeGreaterThanOrEqual(23); // an utterance cut by an underrun lacks its look-ahead tail
      }
      // While nothing was queued the face rested.
      expect(record.gap[record.gap.length - 1]!.jaw).toBeLessThan(1);
      expect(record.resumed.some((tick) => tick.jaw > 300)).toBe(true);
    });

    it('comes back to its live lag after the main thread stalled (a frozen page) while the microphone went on', async () => {
      const record = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, mediaStreamSource } = window.speechface;
        const { renderFrames, squareBursts } = window.renderLoop;
        const speech = await SpeechFace.create({ model: modelUrl });
        const indices: number[] = [];
        speech.on('frame', (frame) => indices.push(frame.index));
        // A live source: bursts looped into a MediaStream, captured through the worklet like a microphone.
        const player = speech.context.createBufferSource();
        player.buffer = squareBursts(speech.context, [
          [0.3, 0.5],
          [0.3, 0],
        ]);
        player.loop = true;
        const destination = speech.context.createMediaStreamDestination();
        player.connect(destination);
        player.start();
        await speech.connect(mediaStreamSource(destination.stream));
        const before = await renderFrames(speech, { until: () => indices.length >= 75, maxTicks: 1800 });
        const stallStart = performance.now();
        while (performance.now() - stallStart < 1500); // the main thread does not run; the audio thread does
        const stalledUntil = speech.context.currentTime;
        const after = await renderFrames(speech, {
          until: (tick) => tick.contextTime > stalledUntil + 1.5,
          maxTicks: 1800,
        });
        const algorithmicSeconds = speech.latency.algorithmicSeconds;
        player.stop();
        await speech.dispose();
        return { indices, before, after, stalledUntil, algorithmicSeconds };
      }, modelUrl);
      // No frame was lost or repeated across the stall.
      record.indices.slice(1).forEach((index, n) => expect(index).toBe(record.indices[n]! + 1));
      const lag = (tick: { contextTime: number; displayTime: number }) => tick.contextTime - tick.displayTime;
      const lagBefore = Math.max(...record.before.slice(-20).map(lag));
      // One second of audio after the stall, the face is shown as close to the sound as before it.
      const settled = record.after.filter((tick) => tick.contextTime > record.stalledUntil + 1);
      expect(settled.length).toBeGreaterThan(5);
      console.log(
        `live lag: ${(lagBefore * 1000).toFixed(0)} ms before a 1.5 s stall, ` +
          `${(Math.max(...settled.map(lag)) * 1000).toFixed(0)} ms from 1 s after it (algorithmic ${(record.algorithmicSeconds * 1000).toFixed(0)} ms)`,
      );
      for (const tick of settled) expect(lag(tick)).toBeLessThan(lagBefore + 0.25);
    });
  });
});

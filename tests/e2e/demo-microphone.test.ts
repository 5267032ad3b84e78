// The demo's microphone path in headless Chromium: a fake microphone plays a speech WAV framed by 2.5 s silences
// (looped by Chromium); the mouth opening must rise while speech is heard and rest in the silences.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { ViteDevServer } from 'vite';
import { launchChromium, startDemoServer, watchPage } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { modelFramesSince, readHook, useDemoSession, waitForDemoReady } from './demoPage.ts';

/** Audio-clock seconds to listen: one whole loop of the fake microphone's file (2 × 2 s silence + 4.4 s speech). */
const LISTEN_SECONDS = 10;

describe('the demo with a microphone', () => {
  const microphone = speechBetweenSilences(2);
  const session = useDemoSession({ fakeMicrophoneWav: microphone.path });

  it('opens the mouth while the microphone hears speech and rests it in silence', async () => {
    const page = await session.browser.newPage();
    const problems = watchPage(page, session.url);
    await page.goto(session.url);
    await waitForDemoReady(page);
    await page.click('#mic-button');
    // Connected, or the page's own explanation of why not.
    await page.waitForFunction(
      () =>
        window.__speechfaceDemo?.source === 'microphone' ||
        !document.querySelector('#mic-help')?.hasAttribute('hidden'),
      undefined,
      { timeout: 20_000 },
    );
    expect(await page.isHidden('#mic-help'), (await page.textContent('#mic-help')) ?? '').toBe(true);
    expect(await page.getAttribute('#mic-button', 'aria-pressed')).toBe('true');
    const framesBefore = (await readHook(page)).modelFrames;
    // Until the model frames since then span LISTEN_SECONDS of the audio clock (a condition, not a sleep).
    await page.waitForFunction(
      ({ before, seconds }) => {
        const hook = window.__speechfaceDemo;
        const fresh = (hook?.modelFrames ?? 0) - before;
        if (!hook || fresh < 2) return false;
        return hook.modelHistory.at(-1)!.time - hook.modelHistory.at(-fresh)!.time >= seconds;
      },
      { before: framesBefore, seconds: LISTEN_SECONDS },
      { timeout: (LISTEN_SECONDS + 60) * 1000 },
    );
    // Every model frame, classified by the runtime's own speech activity (frame RMS against a dBFS threshold).
    const history = await modelFramesSince(page, framesBefore);

    const speaking = history.filter((sample) => sample.speaking).map((sample) => sample.main.mouthOpening);
    const silent = history.filter((sample) => !sample.speaking).map((sample) => sample.main.mouthOpening);
    expect(speaking.length, 'model frames while the runtime heard speech').toBeGreaterThan(30);
    expect(silent.length, 'model frames in silence').toBeGreaterThan(30);
    const loudest = percentile(speaking, 0.9);
    const quietest = percentile(silent.map(Math.abs), 0.5);
    // FAP units (MNS/1024): speech opens the mouth by tens of units; at rest the smoothed value decays to ~0.
    expect(loudest, `mouth opening in speech (90th percentile) vs silence ${quietest}`).toBeGreaterThan(40);
    expect(loudest).toBeGreaterThan(4 * quietest);
    expect(problems.errors).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    await page.close();
  });
});

function percentile(values: readonly number[], fraction: number): number {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(fraction * sorted.length))] ?? Number.NaN;
}

describe('the demo when the microphone is unavailable', () => {
  let server: ViteDevServer;
  let url: string;

  beforeAll(async () => {
    ({ server, url } = await startDemoServer());
  });

  afterAll(async () => {
    await server?.close();
  });

  // Chromium flags: a prompt that is always denied; or a granted prompt but no capture device at all.
  const cases = [
    { name: 'denied', args: ['--use-fake-device-for-media-stream', '--deny-permission-prompts'], says: /blocked/ },
    { name: 'no device', args: ['--use-fake-ui-for-media-stream'], says: /No microphone/ },
  ];
  for (const { name, args, says } of cases) {
    it(`explains on the page what to do when the microphone is ${name}`, async () => {
      const { browser, close } = await launchChromium({ extraArgs: args });
      try {
        const page = await browser.newPage();
        const problems = watchPage(page, url);
        await page.goto(url);
        await waitForDemoReady(page);
        await page.click('#mic-button');
        await page.waitForSelector('#mic-help:not([hidden])', { timeout: 10_000 });
        expect(await page.textContent('#mic-help')).toMatch(says);
        expect(await page.getAttribute('#mic-button', 'aria-pressed')).toBe('false');
        expect((await readHook(page)).source).toBe('none');
        expect(problems.errors).toEqual([]);
      } finally {
        await close();
      }
    });
  }
});

// A file dropped or picked in the demo plays, and the face follows it: the mouth opens while it speaks, comes back
// to rest when it ends, and the mouth region of the rendered face visibly differs from the neutral face.
import { describe, expect, it } from 'vitest';
import { watchPage } from './browser.ts';
import { meanAbsoluteDifference, speechBetweenSilences } from './demoFixtures.ts';
import { historySince, mouthPixels, pageSeconds, useDemoSession, waitForDemoReady } from './demoPage.ts';

describe('the demo playing a file', () => {
  const session = useDemoSession();

  it('follows a picked WAV file: the mouth opens in its speech and rests after it', async () => {
    const file = speechBetweenSilences(1);
    const page = await session.browser.newPage();
    const problems = watchPage(page, session.url);
    await page.goto(session.url);
    await waitForDemoReady(page);
    const started = await pageSeconds(page);
    await page.setInputFiles('#file-input', file.path);
    // Conditions, not sleeps (generous timeouts for a loaded machine): the file plays, then ends ('sourceend' sets
    // the source back to 'none'), then the face renders on for half a second more.
    await page.waitForFunction(() => window.__speechfaceDemo?.source === 'file', undefined, { timeout: 60_000 });
    await page.waitForFunction(() => window.__speechfaceDemo?.source !== 'file', undefined, {
      timeout: (file.totalSeconds + 60) * 1000,
    });
    const ended = await pageSeconds(page);
    await page.waitForFunction((after) => (window.__speechfaceDemo?.history.at(-1)?.time ?? 0) > after, ended + 0.5, {
      timeout: 60_000,
    });
    const history = await historySince(page, started);
    const opening = history.map((sample) => sample.main.mouthOpening);
    expect(Math.max(...opening), 'the widest mouth opening while the file played, MNS/1024').toBeGreaterThan(40);
    const after = history.filter((sample) => sample.time > ended).map((s) => s.main.mouthOpening);
    expect(after.length, 'render frames after the file ended').toBeGreaterThan(0);
    // At rest: within 20 MNS/1024 (about 2 % of the mouth-nose distance) of the neutral face. The file's last second
    // is silence, so by its end the mouth has had a second to close.
    expect(Math.max(...after.map(Math.abs)), 'mouth opening after the file ended').toBeLessThan(20);
    expect(problems.errors).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    await page.close();
  });

  it('renders a speaking mouth that differs from the neutral one', async () => {
    const page = await session.browser.newPage();
    await page.goto(session.url);
    await waitForDemoReady(page);
    await page.waitForFunction(() => window.__speechfaceDemo?.mouthBox !== null, undefined, { timeout: 60_000 });
    const neutral = await mouthPixels(page);
    const stillNeutral = await mouthPixels(page, { durationMs: 1000 });
    await page.click('#samples button[data-sample="espeak-en-us"]');
    // The widest-open frame from the click until the sample has played to its end (analysed first, then played).
    await page.waitForFunction(() => window.__speechfaceDemo?.source === 'sample', undefined, { timeout: 60_000 });
    const speaking = await mouthPixels(page, { widest: true, whileSource: 'sample' });
    expect(speaking.mouthOpening, 'the widest mouth opening rendered, MNS/1024').toBeGreaterThan(100);
    const box = { x: 0, y: 0, width: neutral.width, height: neutral.height };
    const idleChange = meanAbsoluteDifference(neutral, stillNeutral, box);
    const speechChange = meanAbsoluteDifference(neutral, speaking, box);
    // Mean absolute RGB difference in the mouth box, 0-255: idle life (blinks, small head motion) changes it a
    // little; an open mouth (dark cavity, teeth) changes it a lot.
    expect(speechChange, `mouth-box change in speech vs ${idleChange.toFixed(2)} at rest`).toBeGreaterThan(4);
    expect(speechChange).toBeGreaterThan(2 * idleChange);
    await page.close();
  });
});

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
    await page.waitForFunction(() => window.__speechfaceDemo?.source === 'file', undefined, { timeout: 10_000 });
    await page.waitForTimeout((file.totalSeconds + 1.5) * 1000);
    const history = await historySince(page, started);
    const opening = history.map((sample) => sample.main.mouthOpening);
    expect(Math.max(...opening), 'the widest mouth opening while the file played, MNS/1024').toBeGreaterThan(40);
    const after = history.filter((sample) => sample.time > history.at(-1)!.time - 0.5).map((s) => s.main.mouthOpening);
    // At rest: within 20 MNS/1024 (about 2 % of the mouth-nose distance) of the neutral face.
    expect(Math.max(...after.map(Math.abs)), 'mouth opening 1 s after the file ended').toBeLessThan(20);
    expect(problems.errors).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    await page.close();
  });

  it('renders a speaking mouth that differs from the neutral one', async () => {
    const page = await session.browser.newPage();
    await page.goto(session.url);
    await waitForDemoReady(page);
    await page.waitForFunction(() => window.__speechfaceDemo?.mouthBox !== null, undefined, { timeout: 10_000 });
    const neutral = await mouthPixels(page);
    const stillNeutral = await mouthPixels(page, 1000);
    await page.click('#samples button[data-sample="espeak-en-us"]');
    const speaking = await mouthPixels(page, 4000, true);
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

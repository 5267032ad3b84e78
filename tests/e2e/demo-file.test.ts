// A file dropped or picked in the demo plays, and the face follows it: the mouth opens while it speaks, comes back
// to rest when it ends, and the mouth region of the rendered face visibly differs from the neutral face.
import { describe, expect, it } from 'vitest';
import { watchPage } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { historySince, mouthPixels, pageSeconds, useDemoSession, waitForDemoReady, type Pixels } from './demoPage.ts';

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
    // Reduced motion turns the demo's idle life (blinks, gaze, head drift) off, so the face at rest stands still
    // however long a loaded machine takes between the two captures.
    await page.emulateMedia({ reducedMotion: 'reduce' });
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
    const idleChange = alignedDifference(neutral, stillNeutral);
    const speechChange = alignedDifference(neutral, speaking);
    console.log(`mouth-box change: ${speechChange.toFixed(2)} in speech, ${idleChange.toFixed(2)} at rest (0-255)`);
    // Mean absolute RGB difference in the mouth box, 0-255, at the best alignment (the box's whole-pixel rounding).
    // With idle life off (reduced motion) the face at rest stands still: measured 0.00 at rest, 3.7-4.7 for the
    // widest open mouth (dark cavity, teeth), on idle and loaded machines.
    expect(idleChange, 'mouth-box change at rest with reduced motion').toBeLessThan(0.5);
    expect(speechChange, `mouth-box change in speech vs ${idleChange.toFixed(2)} at rest`).toBeGreaterThan(2);
    await page.close();
  });
});

/**
 * The smallest mean absolute RGB difference (0-255) of two mouth-box captures over shifts of the second by up to
 * `maxShiftPixels` each way, compared inside the first's box less that margin.
 */
function alignedDifference(first: Pixels, second: Pixels, maxShiftPixels = 4): number {
  const width = Math.min(first.width, second.width) - 2 * maxShiftPixels;
  const height = Math.min(first.height, second.height) - 2 * maxShiftPixels;
  let best = Number.POSITIVE_INFINITY;
  for (let dy = -maxShiftPixels; dy <= maxShiftPixels; dy += 1)
    for (let dx = -maxShiftPixels; dx <= maxShiftPixels; dx += 1) {
      let total = 0;
      for (let y = maxShiftPixels; y < maxShiftPixels + height; y += 1)
        for (let x = maxShiftPixels; x < maxShiftPixels + width; x += 1) {
          const a = (y * first.width + x) * 4;
          const b = ((y + dy) * second.width + x + dx) * 4;
          for (let channel = 0; channel < 3; channel += 1)
            total += Math.abs(first.data[a + channel]! - second.data[b + channel]!);
        }
      best = Math.min(best, total / (width * height * 3));
    }
  return best;
}

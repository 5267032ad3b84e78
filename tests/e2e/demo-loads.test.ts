// The demo site starts cleanly: its face and default model load with no console error and no request leaving the
// origin; its controls are reachable with the keyboard; it fits a phone's screen.
import { describe, expect, it } from 'vitest';
import { DEFAULT_MODEL_NAMES } from '../../src/inference/modelChoice.ts';
import { watchPage } from './browser.ts';
import { readHook, useDemoSession, waitForDemoReady } from './demoPage.ts';

describe('the demo site', () => {
  const session = useDemoSession();

  it('loads its face and model with no console errors and no request leaving the origin', async () => {
    const page = await session.browser.newPage();
    const problems = watchPage(page, session.url);
    await page.goto(session.url);
    expect(await page.locator('h1').textContent()).toContain('speechface');
    await waitForDemoReady(page);
    const hook = await readHook(page);
    expect(hook.model).toBe('default');
    expect(hook.face).toBe('mpeg4');
    // "Default" is the runtime's own choice: the shipped default of each kind of source.
    const readout = await page.textContent('#readout-model');
    for (const name of Object.values(DEFAULT_MODEL_NAMES)) expect(readout).toContain(name);
    expect(await page.locator('#samples button').count()).toBeGreaterThanOrEqual(6);
    expect(problems.errors).toEqual([]);
    expect(problems.foreignRequests).toEqual([]);
    await page.close();
  });

  it('switches to the shipped ARKit and VRM avatars and back without errors', async () => {
    const page = await session.browser.newPage();
    const problems = watchPage(page, session.url);
    await page.goto(session.url);
    await waitForDemoReady(page);
    for (const face of ['arkit', 'vrm', 'mpeg4']) {
      await page.check(`input[name="face"][value="${face}"]`);
      await page.waitForFunction((kind) => window.__speechfaceDemo?.face === kind, face, { timeout: 30_000 });
    }
    expect(await page.textContent('#stage-status')).toBe('');
    expect(problems.errors).toEqual([]);
    await page.close();
  });

  it('lets the keyboard reach every control', async () => {
    const page = await session.browser.newPage();
    await page.goto(session.url);
    await waitForDemoReady(page);
    // Every element that takes focus, named by id, sample, expression or radio group.
    await page.evaluate(() => {
      const reached: string[] = [];
      (window as unknown as { __reached: string[] }).__reached = reached;
      document.addEventListener('focusin', (event) => {
        const target = event.target as HTMLInputElement;
        reached.push(target.id || target.dataset.sample || target.dataset.expression || target.name);
      });
    });
    for (let press = 0; press < 30; press += 1) await page.keyboard.press('Tab');
    const reached = await page.evaluate(() => (window as unknown as { __reached: string[] }).__reached);
    for (const control of ['mic-button', 'file-input', 'espeak-en-us', 'model', 'face', 'joy', 'overlay-toggle'])
      expect(reached, `Tab reaches ${control}`).toContain(control);
    await page.close();
  });

  it('fits a phone screen with the face first', async () => {
    const page = await session.browser.newPage();
    await page.setViewportSize({ width: 390, height: 844 });
    await page.goto(session.url);
    await waitForDemoReady(page);
    const layout = await page.evaluate(() => {
      const stage = document.querySelector('#stage')!.getBoundingClientRect();
      return { scrollWidth: document.documentElement.scrollWidth, stageTop: stage.top, stageWidth: stage.width };
    });
    expect(layout.scrollWidth, 'no horizontal scrolling').toBeLessThanOrEqual(390);
    expect(layout.stageTop, 'the face is on the first screen').toBeLessThan(200);
    expect(layout.stageWidth).toBeGreaterThan(300);
    await page.close();
  });
});

import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { FrameLoop } from '../../../src/element/frameLoop.ts';

/** Animation frames run by hand: `runFrame()` calls what was requested since the last one. */
let frameCallbacks: Map<number, FrameRequestCallback>;

beforeEach(() => {
  vi.useFakeTimers();
  frameCallbacks = new Map();
  let next = 1;
  vi.stubGlobal('requestAnimationFrame', (callback: FrameRequestCallback) => {
    frameCallbacks.set(next, callback);
    return next++;
  });
  vi.stubGlobal('cancelAnimationFrame', (id: number) => frameCallbacks.delete(id));
});

afterEach(() => {
  vi.useRealTimers();
  vi.unstubAllGlobals();
});

function runFrame(): void {
  const callbacks = [...frameCallbacks.values()];
  frameCallbacks.clear();
  for (const callback of callbacks) callback(performance.now());
}

describe('FrameLoop', () => {
  it('renders once per animation frame while visible', () => {
    const ticks: boolean[] = [];
    const loop = new FrameLoop((_deltaTime, render) => ticks.push(render));
    loop.start();
    loop.setVisible(true);
    runFrame();
    runFrame();
    vi.advanceTimersByTime(1000);
    expect(ticks).toEqual([true, true]);
    expect(loop.rendering).toBe(true);
  });

  it('requests no animation frame while hidden, and advances the runtime on a slow timer without rendering', () => {
    const ticks: boolean[] = [];
    const loop = new FrameLoop((_deltaTime, render) => ticks.push(render));
    loop.start();
    loop.setVisible(true);
    loop.setVisible(false);
    expect(frameCallbacks.size).toBe(0);
    vi.advanceTimersByTime(1000);
    expect(ticks).toEqual([false, false, false, false]);
    expect(loop.rendering).toBe(false);
  });

  it('hands steps of at most 0.1 s after a long pause', () => {
    const steps: number[] = [];
    const loop = new FrameLoop((deltaTime) => steps.push(deltaTime));
    loop.start();
    loop.setVisible(true);
    runFrame();
    vi.advanceTimersByTime(5000);
    runFrame();
    expect(steps[0]).toBe(0);
    expect(steps[1]).toBeCloseTo(0.1, 9);
  });

  it('does nothing once stopped', () => {
    const ticks: boolean[] = [];
    const loop = new FrameLoop((_deltaTime, render) => ticks.push(render));
    loop.start();
    loop.setVisible(true);
    loop.stop();
    runFrame();
    loop.setVisible(false);
    vi.advanceTimersByTime(1000);
    expect(ticks).toEqual([]);
  });
});

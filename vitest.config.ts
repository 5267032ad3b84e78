import { defineConfig } from 'vitest/config';

// Two projects: fast unit tests (Node), and browser end-to-end tests that drive Debian's Chromium
// through playwright-core, and Firefox ESR through puppeteer-core in tests/e2e/firefox-*.test.ts (run one file at
// a time: each starts a browser).
export default defineConfig({
  test: {
    projects: [
      {
        test: {
          name: 'unit',
          include: ['tests/unit/**/*.test.ts'],
          environment: 'node',
          // Vitest's 5 s default is a wall-clock bound: under load 20+ on 2 cores, tests that load a model, a lazy
          // chunk or a custom element's first frame took longer (defineElement, speechfaceLifecycle) and failed.
          testTimeout: 30_000,
          hookTimeout: 60_000,
        },
      },
      {
        test: {
          name: 'e2e',
          include: ['tests/e2e/**/*.test.ts'],
          environment: 'node',
          testTimeout: 120_000,
          hookTimeout: 180_000,
          fileParallelism: false,
        },
      },
    ],
  },
});

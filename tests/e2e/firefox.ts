// Debian's Firefox ESR for the browser tests, driven over WebDriver BiDi by puppeteer-core, with an audio device it
// can open: a PulseAudio server of its own (one null sink, clocked in real time like a sound card) in a temporary
// HOME, so that an AudioContext runs at the pace of the wall clock. Fake microphone by prefs (a tone, not a file).
// What differs from Chromium: docs/browsers.md.
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import puppeteer, { type Browser, type Page } from 'puppeteer-core';

const FIREFOX_CANDIDATES = ['/usr/bin/firefox-esr'];
const SETUP = 'run `bash scripts/setup-system.sh` (installs Debian firefox-esr and pulseaudio)';

/** Firefox ESR's executable: $FIREFOX_PATH, else Debian's; a missing one fails the test file, it is not skipped. */
export function firefoxPath(): string {
  const candidates = process.env.FIREFOX_PATH ? [process.env.FIREFOX_PATH] : FIREFOX_CANDIDATES;
  const found = candidates.find((path) => existsSync(path));
  if (!found) throw new Error(`Firefox ESR not found at ${candidates.join(', ')}: ${SETUP}`);
  return found;
}

/**
 * Starts `pulseaudio` with one null sink on a socket in `home`; resolves once the socket exists. Firefox plays into
 * it through its usual backend (cubeb over PulseAudio), and the sink consumes the audio at the real-time rate. (An
 * ALSA null device, the other way to give Firefox a device here, takes samples as fast as they come: the
 * AudioContext's clock then ran hundreds of times faster than the wall clock.)
 */
async function startPulseAudio(home: string): Promise<{ server: string; process: ChildProcess }> {
  if (!['/usr/bin/pulseaudio', '/bin/pulseaudio'].some((path) => existsSync(path)))
    throw new Error(`pulseaudio not found (Firefox's audio device in the tests): ${SETUP}`);
  const socket = join(home, 'pulse.sock');
  const child = spawn(
    'pulseaudio',
    [
      '--daemonize=no',
      '--exit-idle-time=-1',
      '-n', // no default configuration: only the two modules below
      '--disable-shm=yes',
      '--load=module-null-sink sink_name=speechface_null',
      `--load=module-native-protocol-unix socket=${socket} auth-anonymous=1`,
      '--log-target=stderr',
      '--log-level=error',
    ],
    { env: { ...process.env, HOME: home, XDG_RUNTIME_DIR: home }, stdio: ['ignore', 'ignore', 'pipe'] },
  );
  let stderr = '';
  child.stderr?.on('data', (chunk: Buffer) => (stderr += chunk.toString()));
  for (let waited = 0; !existsSync(socket); waited += 50) {
    if (child.exitCode !== null || waited > 20_000) {
      child.kill();
      throw new Error(`pulseaudio did not start (exit ${child.exitCode}): ${stderr.trim()}`);
    }
    await new Promise((resolve) => setTimeout(resolve, 50));
  }
  return { server: `unix:${socket}`, process: child };
}

/** Launches headless Firefox ESR with a fresh profile, its own PulseAudio, autoplay allowed and a fake microphone. */
export async function launchFirefox(): Promise<{ browser: Browser; close(): Promise<void> }> {
  const executablePath = firefoxPath();
  const home = mkdtempSync(join(tmpdir(), 'speechface-firefox-'));
  const pulse = await startPulseAudio(home);
  try {
    const browser = await puppeteer.launch({
      browser: 'firefox',
      executablePath,
      headless: true,
      env: { ...process.env, HOME: home, XDG_RUNTIME_DIR: home, PULSE_SERVER: pulse.server },
      extraPrefsFirefox: {
        // Audio starts without a gesture, as Chromium's --autoplay-policy=no-user-gesture-required.
        'media.autoplay.default': 0,
        'media.autoplay.block-webaudio': false,
        // getUserMedia gets Firefox's fake microphone (a tone) with no permission prompt.
        'media.navigator.streams.fake': true,
        'media.navigator.permission.disabled': true,
      },
    });
    return {
      browser,
      close: async () => {
        await browser.close();
        pulse.process.kill();
        rmSync(home, { recursive: true, force: true });
      },
    };
  } catch (error) {
    pulse.process.kill();
    throw error;
  }
}

export type { Browser, Page };

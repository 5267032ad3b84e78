// The demo site. It imports only the public entry, like any user; it owns the frame loop.
import {
  SpeechFace,
  VERSION,
  bufferSource,
  isSpeechFaceError,
  mediaElementSource,
  microphoneSource,
  type SpeechFaceError,
} from '../src/index.ts';
import {
  checkedValue,
  element,
  loadSamples,
  renderExpressionSliders,
  renderSamples,
  sampleUrl,
  wireFileDrop,
  type Sample,
} from './controls.ts';
import { FapPlot } from './fapPlot.ts';
import { FeaturePointOverlay, mouthBox } from './featurePointOverlay.ts';
import { mainFapValues } from './mainFaps.ts';
import { Stage, type FaceKind } from './stage.ts';
import { createTestHook, recordHistory, recordSpeechEvent, speakingAt, type DemoSource } from './testHook.ts';

const EXPRESSIONS = ['joy', 'sadness', 'anger', 'fear', 'disgust', 'surprise'] as const;
/**
 * The model switch: "Default" is the runtime's own choice (no `model` option: each kind of source gets its shipped
 * default, a live model for the microphone and videos, a playback model for samples and files), or `?model=URL` (a
 * sidecar on this site) tries your own for every source; "paper" by URL, relative to the page (so the built site
 * works from a sub-path).
 */
const ownModel = new URLSearchParams(location.search).get('model');
const MODEL_CHOICES: Record<string, { model?: string }> = {
  default: ownModel === null ? {} : { model: ownModel },
  paper: { model: './models/paper.json' },
};

/** The readout of the loaded models: one line where one model serves every source, else each kind's. */
function describeModels(models: SpeechFace['models']): string {
  const lookahead = (model: SpeechFace['model']): string => `${Math.round(model.sidecar.lookaheadSeconds * 1000)} ms`;
  const rate = `${models.live.sidecar.output.frameRateHz} frames/s`;
  if (models.live === models.playback)
    return `${models.live.sidecar.name}, ${rate}, look-ahead ${lookahead(models.live)}`;
  return (
    `${models.live.sidecar.name} for live sources (look-ahead ${lookahead(models.live)}), ` +
    `${models.playback.sidecar.name} for playback (${lookahead(models.playback)}), ${rate}`
  );
}

const hook = createTestHook();
const stageStatus = element<HTMLElement>('#stage-status');
const micButton = element<HTMLButtonElement>('#mic-button');
const stopButton = element<HTMLButtonElement>('#stop-button');
const micHelp = element<HTMLElement>('#mic-help');
const fileInput = element<HTMLInputElement>('#file-input');
const media = element<HTMLVideoElement>('#media');
const plot = new FapPlot(element<HTMLCanvasElement>('#fap-plot'), element<HTMLElement>('#fap-legend'));
const readout = {
  latency: element<HTMLElement>('#readout-latency'),
  processing: element<HTMLElement>('#readout-processing'),
  model: element<HTMLElement>('#readout-model'),
  render: element<HTMLElement>('#readout-render'),
};
const stage = new Stage(element<HTMLCanvasElement>('#face-canvas'));
const overlay = new FeaturePointOverlay(element<HTMLCanvasElement>('#overlay-canvas'));
const overlayToggle = element<HTMLInputElement>('#overlay-toggle');
let speech: SpeechFace | null = null;
let speaking = false;
let samples: Sample[] = [];

document.title = `speechface ${VERSION} demo`;

function say(message: string): void {
  stageStatus.textContent = message;
}

function fail(message: string, error: unknown): void {
  const detail = error instanceof Error ? error.message : String(error);
  hook.status = 'error';
  hook.error = `${message}: ${detail}`;
  say(`${message}. ${detail}`);
}

function setInputsEnabled(enabled: boolean): void {
  micButton.disabled = !enabled;
  fileInput.disabled = !enabled;
  for (const button of document.querySelectorAll<HTMLButtonElement>('#samples button')) button.disabled = !enabled;
}

function setSource(source: DemoSource): void {
  hook.source = source;
  stopButton.disabled = source === 'none';
  micButton.setAttribute('aria-pressed', String(source === 'microphone'));
  micButton.textContent = source === 'microphone' ? 'Stop microphone' : 'Start microphone';
}

async function loadModel(name: string): Promise<void> {
  const choice = MODEL_CHOICES[name];
  if (!choice) throw new Error(`no model named ${name}`);
  setInputsEnabled(false);
  say(`Loading the ${name} model…`);
  const previous = speech;
  speech = null;
  await previous?.dispose();
  setSource('none');
  const next = await SpeechFace.create(choice);
  next.on('frame', (frame) => {
    hook.modelFrames += 1;
    recordHistory(hook.modelHistory, {
      time: frame.time,
      main: mainFapValues(frame.values),
      speaking: speakingAt(hook, frame.time),
    });
  });
  next.on('sourceend', () => {
    if (hook.source === 'sample' || hook.source === 'file') setSource('none');
  });
  next.on('speechstart', ({ time }) => {
    speaking = true;
    recordSpeechEvent(hook, { kind: 'speechstart', time });
  });
  next.on('speechend', ({ time }) => {
    speaking = false;
    recordSpeechEvent(hook, { kind: 'speechend', time });
  });
  next.on('error', (error: SpeechFaceError) => say(error.message));
  speech = next;
  hook.model = name;
  readout.model.textContent = describeModels(next.models);
  setInputsEnabled(true);
  say('');
}

async function connect(source: DemoSource, start: (speech: SpeechFace) => Promise<void>): Promise<void> {
  if (!speech) return;
  micHelp.hidden = true;
  media.pause();
  try {
    await speech.resume();
    await start(speech);
    setSource(source);
  } catch (error) {
    setSource('none');
    explainInputError(error);
  }
}

function explainInputError(error: unknown): void {
  micHelp.hidden = false;
  if (isSpeechFaceError(error, 'MICROPHONE_PERMISSION_DENIED'))
    micHelp.textContent =
      'The browser blocked the microphone. Allow it for this site (the microphone icon in the address bar, or the ' +
      'site settings), then press Start microphone again. You can also play a sample or a file.';
  else if (isSpeechFaceError(error, 'NO_INPUT_DEVICE'))
    micHelp.textContent =
      'No microphone was found. Plug one in or enable it in your system settings, then try again — or play a ' +
      'sample or a file instead.';
  else micHelp.textContent = error instanceof Error ? error.message : String(error);
}

async function playSample(sample: Sample): Promise<void> {
  if (/\.(mp4|webm)$/.test(sample.file)) {
    await playVideo(sampleUrl(sample));
    return;
  }
  await connect('sample', (speech) => speech.connect(bufferSource(sampleUrl(sample))));
}

async function playVideo(url: string): Promise<void> {
  media.hidden = false;
  media.src = url;
  await connect('file', async (speech) => {
    await speech.connect(mediaElementSource(media));
    await media.play();
  });
}

async function playFile(file: File): Promise<void> {
  if (file.type.startsWith('video/')) {
    await playVideo(URL.createObjectURL(file));
    return;
  }
  media.hidden = true;
  const bytes = await file.arrayBuffer();
  await connect('file', (speech) => speech.connect(bufferSource(bytes)));
}

micButton.addEventListener('click', () => {
  if (hook.source === 'microphone') {
    void speech?.disconnect();
    setSource('none');
    return;
  }
  void connect('microphone', (speech) => speech.connect(microphoneSource()));
});
stopButton.addEventListener('click', () => {
  media.pause();
  void speech?.disconnect();
  setSource('none');
});
wireFileDrop(element<HTMLElement>('#drop-zone'), fileInput, (file) => void playFile(file));

for (const input of document.querySelectorAll<HTMLInputElement>('#model-choice input')) {
  input.addEventListener('change', () => {
    const name = checkedValue(document, 'model') ?? 'default';
    loadModel(name).catch((error: unknown) => fail(`The ${name} model could not be loaded`, error));
  });
}
for (const input of document.querySelectorAll<HTMLInputElement>('#face-choice input')) {
  input.addEventListener('change', () => {
    const kind = (checkedValue(document, 'face') ?? 'mpeg4') as FaceKind;
    say('Loading the face…');
    stage
      .show(kind)
      .then(() => {
        hook.face = kind;
        say('');
      })
      .catch((error: unknown) => fail('The face could not be loaded', error));
  });
}
overlayToggle.addEventListener('change', () => {
  overlay.visible = overlayToggle.checked;
});
renderExpressionSliders(element<HTMLFieldSetElement>('#expressions'), EXPRESSIONS, (expression, intensity) =>
  stage.setExpression(expression, intensity),
);

let lastRender = performance.now();
let renderSeconds = 0;
function frame(): void {
  const now = performance.now();
  const deltaTime = Math.min(0.1, (now - lastRender) / 1000);
  lastRender = now;
  const started = performance.now();
  if (speech) {
    const speechFrame = speech.update(deltaTime);
    stage.applyFaps(speechFrame); // values and the mask of the FAPs the speech drives
    hook.lastFrame = { time: speechFrame.time, values: Array.from(speechFrame.values) };
    const latency = speech.latency;
    // totalSeconds: how far the face lags the sound (0 for playback, which is analysed ahead and scheduled);
    // processingSeconds: main-thread time from a live audio chunk's arrival to its FAP frames.
    readout.latency.textContent = `${Math.round(latency.totalSeconds * 1000)} ms behind the sound`;
    readout.processing.textContent = `${(latency.processingSeconds * 1000).toFixed(1)} ms per audio chunk`;
  }
  stage.render(deltaTime);
  const face = stage.mpeg4Face;
  const points = face ? overlay.project(face, stage.camera) : [];
  hook.mouthBox = mouthBox(points);
  overlay.draw(points);
  renderSeconds = 0.95 * renderSeconds + 0.05 * ((performance.now() - started) / 1000);
  readout.render.textContent = `${(renderSeconds * 1000).toFixed(1)} ms, ${Math.round(1 / Math.max(deltaTime, 1e-3))} fps`;
  const main = mainFapValues(stage.composedFaps());
  plot.push(now / 1000, main);
  plot.draw(now / 1000);
  recordHistory(hook.history, { time: now / 1000, main, speaking });
  requestAnimationFrame(frame);
}

async function start(): Promise<void> {
  say('Loading the face…');
  await stage.show('mpeg4');
  hook.face = 'mpeg4';
  requestAnimationFrame(frame);
  await loadModel('default');
  for (const input of document.querySelectorAll<HTMLInputElement>('.settings input'))
    input.disabled = input.name === 'face' && !(await Stage.canShow(input.value as FaceKind));
  hook.status = 'ready';
}

loadSamples()
  .then((loaded) => {
    samples = loaded;
    renderSamples(element<HTMLElement>('#samples'), samples, (sample) => void playSample(sample));
    setInputsEnabled(speech !== null);
  })
  .catch((error: unknown) => {
    element<HTMLElement>('#samples').textContent = `The samples could not be loaded: ${String(error)}`;
  });
start().catch((error: unknown) => fail('The demo could not start', error));

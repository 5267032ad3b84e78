// The demo site. It imports only the public entry, like any user.
import { VERSION, createFapValues } from '../src/index.ts';
import { element, loadSamples, renderExpressionSliders, renderSamples } from './controls.ts';
import { FapPlot } from './fapPlot.ts';
import { mainFapValues } from './mainFaps.ts';
import { createTestHook, recordHistory } from './testHook.ts';

const EXPRESSIONS = ['joy', 'sadness', 'anger', 'fear', 'disgust', 'surprise'] as const;

const hook = createTestHook();
const stageStatus = element<HTMLElement>('#stage-status');
const plot = new FapPlot(element<HTMLCanvasElement>('#fap-plot'), element<HTMLElement>('#fap-legend'));
const faps = createFapValues();

document.title = `speechface ${VERSION} demo`;
stageStatus.textContent = 'The face and the speech model are loading…';
renderExpressionSliders(element<HTMLFieldSetElement>('#expressions'), EXPRESSIONS, () => {});

loadSamples()
  .then((samples) => renderSamples(element<HTMLElement>('#samples'), samples, () => {}))
  .catch((error: unknown) => {
    element<HTMLElement>('#samples').textContent = `The samples could not be loaded: ${String(error)}`;
  });

function frame(): void {
  const now = performance.now() / 1000;
  const main = mainFapValues(faps);
  plot.push(now, main);
  plot.draw(now);
  recordHistory(hook, { time: now, main, speaking: false });
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

// The demo's controls, built from data so that the page stays plain HTML: sample buttons, the file drop zone,
// expression sliders. Each returns a way to enable it once the face and the model are ready.

export interface Sample {
  name: string;
  /** Relative to samples/ on this site. */
  file: string;
  /** BCP 47 tag of the spoken language. */
  language: string;
  title: string;
  durationSeconds: number;
  credit: string;
}

/** Relative to the page, so the built site works from a sub-path. */
const SAMPLES_URL = './samples/samples.json';

export async function loadSamples(): Promise<Sample[]> {
  const response = await fetch(SAMPLES_URL);
  if (!response.ok) throw new Error(`${SAMPLES_URL}: HTTP ${response.status}`);
  return (await response.json()) as Sample[];
}

export function sampleUrl(sample: Sample): string {
  return `./samples/${sample.file}`;
}

/** One button per sample; `onPlay` gets the sample. */
export function renderSamples(list: HTMLElement, samples: readonly Sample[], onPlay: (sample: Sample) => void): void {
  list.replaceChildren();
  for (const sample of samples) {
    const item = document.createElement('li');
    const button = document.createElement('button');
    button.type = 'button';
    button.dataset.sample = sample.name;
    button.title = `${sample.credit} (${sample.durationSeconds.toFixed(1)} s)`;
    const title = document.createElement('span');
    title.lang = sample.language;
    title.textContent = sample.title;
    const language = document.createElement('span');
    language.className = 'language';
    language.textContent = sample.language;
    button.append(title, language);
    button.addEventListener('click', () => onPlay(sample));
    item.append(button);
    list.append(item);
  }
}

/** The drop zone and its file input; `onFile` gets each dropped or picked audio or video file. */
export function wireFileDrop(zone: HTMLElement, input: HTMLInputElement, onFile: (file: File) => void): void {
  input.addEventListener('change', () => {
    const file = input.files?.[0];
    if (file) onFile(file);
    input.value = '';
  });
  zone.addEventListener('dragover', (event) => {
    event.preventDefault();
    zone.classList.add('dragging');
  });
  zone.addEventListener('dragleave', () => zone.classList.remove('dragging'));
  zone.addEventListener('drop', (event) => {
    event.preventDefault();
    zone.classList.remove('dragging');
    const file = event.dataTransfer?.files[0];
    if (file) onFile(file);
  });
}

/** A labelled range slider per expression, intensity 0–1; `onChange(expression, intensity)`. */
export function renderExpressionSliders<Expression extends string>(
  fieldset: HTMLFieldSetElement,
  expressions: readonly Expression[],
  onChange: (expression: Expression, intensity: number) => void,
): HTMLInputElement[] {
  const sliders: HTMLInputElement[] = [];
  for (const expression of expressions) {
    const row = document.createElement('label');
    row.className = 'slider';
    const name = document.createElement('span');
    name.textContent = expression;
    const slider = document.createElement('input');
    slider.type = 'range';
    slider.min = '0';
    slider.max = '1';
    slider.step = '0.05';
    slider.value = '0';
    slider.dataset.expression = expression;
    slider.setAttribute('aria-label', `${expression} intensity`);
    const output = document.createElement('output');
    output.textContent = '0.00';
    slider.addEventListener('input', () => {
      const intensity = Number(slider.value);
      output.textContent = intensity.toFixed(2);
      onChange(expression, intensity);
    });
    row.append(name, slider, output);
    fieldset.append(row);
    sliders.push(slider);
  }
  return sliders;
}

/** The value of the checked radio button named `name` inside `root`. */
export function checkedValue(root: ParentNode, name: string): string | undefined {
  return root.querySelector<HTMLInputElement>(`input[name="${name}"]:checked`)?.value;
}

export function element<T extends HTMLElement>(selector: string): T {
  const found = document.querySelector<T>(selector);
  if (!found) throw new Error(`the demo page has no ${selector}`);
  return found;
}

// A scrolling line plot of the main FAPs on a canvas: the last `windowSeconds`, newest on the right, each trace
// scaled to a shared symmetric range that grows with what it has seen (so silence reads as a flat line at 0).
import { MAIN_FAPS, type MainFapValues } from './mainFaps.ts';

export class FapPlot {
  private readonly context: CanvasRenderingContext2D;
  /** [samples] per trace, a ring buffer; `times` in seconds on the caller's clock. */
  private readonly traces: Float32Array[];
  private readonly times: Float64Array;
  private next = 0;
  private count = 0;
  private range = 50;

  constructor(
    private readonly canvas: HTMLCanvasElement,
    legend: HTMLElement,
    private readonly windowSeconds = 6,
    capacity = 1024,
  ) {
    const context = canvas.getContext('2d');
    if (!context) throw new Error('the FAP plot needs a 2D canvas context');
    this.context = context;
    this.traces = MAIN_FAPS.map(() => new Float32Array(capacity));
    this.times = new Float64Array(capacity);
    for (const fap of MAIN_FAPS) {
      const item = document.createElement('li');
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = fap.color;
      item.append(swatch, `${fap.label}, ${fap.unit}`);
      legend.append(item);
    }
  }

  /** Adds one sample at `timeSeconds` (monotonic, e.g. performance.now() / 1000). */
  push(timeSeconds: number, values: MainFapValues): void {
    MAIN_FAPS.forEach((fap, trace) => {
      const value = values[fap.id];
      this.traces[trace]![this.next] = Number.isFinite(value) ? value : 0;
      this.range = Math.max(this.range, Math.abs(value) * 1.1 || 0);
    });
    this.times[this.next] = timeSeconds;
    this.next = (this.next + 1) % this.times.length;
    this.count = Math.min(this.count + 1, this.times.length);
  }

  draw(nowSeconds: number): void {
    const { canvas, context } = this;
    const pixelRatio = globalThis.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(canvas.clientWidth * pixelRatio));
    const height = Math.max(1, Math.round(canvas.clientHeight * pixelRatio));
    if (canvas.width !== width || canvas.height !== height) {
      canvas.width = width;
      canvas.height = height;
    }
    context.clearRect(0, 0, width, height);
    context.strokeStyle = 'rgb(128 128 128 / 40%)';
    context.lineWidth = 1;
    context.beginPath();
    context.moveTo(0, height / 2);
    context.lineTo(width, height / 2);
    context.stroke();
    context.fillStyle = 'rgb(128 128 128 / 90%)';
    context.font = `${11 * pixelRatio}px system-ui, sans-serif`;
    context.fillText(`±${Math.round(this.range)}`, 4 * pixelRatio, 12 * pixelRatio);

    const capacity = this.times.length;
    const oldest = (this.next - this.count + capacity) % capacity;
    const x = (time: number): number => width * (1 - (nowSeconds - time) / this.windowSeconds);
    const y = (value: number): number => height / 2 - (value / this.range) * (height / 2 - 2);
    context.lineWidth = 2 * pixelRatio;
    MAIN_FAPS.forEach((fap, trace) => {
      const samples = this.traces[trace]!;
      context.strokeStyle = fap.color;
      context.beginPath();
      let started = false;
      for (let i = 0; i < this.count; i += 1) {
        const index = (oldest + i) % capacity;
        const time = this.times[index]!;
        if (nowSeconds - time > this.windowSeconds) continue;
        if (started) context.lineTo(x(time), y(samples[index]!));
        else context.moveTo(x(time), y(samples[index]!));
        started = true;
      }
      context.stroke();
    });
  }
}

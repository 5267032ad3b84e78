// When the element is worth drawing: on screen (IntersectionObserver) and in a visible document; and whether the
// visitor asked for reduced motion. Each watcher returns its own stop function.

/** Calls `onChange(visible)` whenever the element enters or leaves the viewport or the document is hidden/shown. */
export function watchVisibility(element: Element, onChange: (visible: boolean) => void): () => void {
  let onScreen = true; // until the observer's first report (it reports at once)
  const report = (): void => onChange(onScreen && document.visibilityState !== 'hidden');
  const observer =
    typeof IntersectionObserver === 'undefined'
      ? undefined
      : new IntersectionObserver((entries) => {
          const last = entries[entries.length - 1];
          if (!last) return;
          onScreen = last.isIntersecting;
          report();
        });
  observer?.observe(element);
  document.addEventListener('visibilitychange', report);
  report();
  return () => {
    observer?.disconnect();
    document.removeEventListener('visibilitychange', report);
  };
}

const REDUCED_MOTION = '(prefers-reduced-motion: reduce)';

/** Whether reduced motion is asked for now; `onChange` hears later changes until the returned stop is called. */
export function watchReducedMotion(onChange: (reduced: boolean) => void): { reduced: boolean; stop: () => void } {
  if (typeof matchMedia !== 'function') return { reduced: false, stop: () => undefined };
  const query = matchMedia(REDUCED_MOTION);
  const listener = (event: MediaQueryListEvent): void => onChange(event.matches);
  query.addEventListener('change', listener);
  return { reduced: query.matches, stop: () => query.removeEventListener('change', listener) };
}

/** Calls `onResize(widthCssPx, heightCssPx)` with the element's content box now and whenever CSS resizes it. */
export function watchSize(element: Element, onResize: (widthCssPx: number, heightCssPx: number) => void): () => void {
  const box = element.getBoundingClientRect();
  onResize(box.width, box.height);
  if (typeof ResizeObserver === 'undefined') return () => undefined;
  const observer = new ResizeObserver((entries) => {
    const rect = entries[entries.length - 1]?.contentRect;
    if (rect) onResize(rect.width, rect.height);
  });
  observer.observe(element);
  return () => observer.disconnect();
}

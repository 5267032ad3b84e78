// Bounding a step that may never settle (a stalled server, a runtime that never finishes initialising): the
// promise or, after `timeoutSeconds`, the error `onTimeout` makes. Never a hung page.

/** The default bound on each step of loading a model (fetching a file, initialising onnxruntime-web), in seconds. */
export const DEFAULT_LOAD_TIMEOUT_SECONDS = 30;

/**
 * Resolves or rejects as `promise` does, or rejects with `onTimeout()` once `timeoutSeconds` (s) have passed first.
 * `Infinity` waits for ever.
 */
export function withTimeout<T>(promise: Promise<T>, timeoutSeconds: number, onTimeout: () => Error): Promise<T> {
  if (timeoutSeconds === Infinity) return promise;
  let timer: ReturnType<typeof setTimeout> | undefined;
  const timeout = new Promise<never>((_, reject) => {
    timer = setTimeout(() => reject(onTimeout()), timeoutSeconds * 1000);
  });
  return Promise.race([promise, timeout]).finally(() => clearTimeout(timer));
}

// Just enough of a page for `<speech-face>` to run in Node: an HTMLElement stand-in (attributes that call
// attributeChangedCallback, a shadow root, events through Node's EventTarget), `document`, CSSStyleSheet and an
// animation-frame clock that never fires. Its canvas has no WebGL (`getContext` gives null, as a browser with WebGL
// off does). Install it with vi.stubGlobal before importing the element (the element picks its base class at import).
import { vi } from 'vitest';

class FakeElement extends EventTarget {
  static readonly observedAttributes: readonly string[] = [];
  shadowRoot: { adoptedStyleSheets: unknown[]; replaceChildren(...nodes: unknown[]): void } | null = null;
  isConnected = false;
  private readonly attributes = new Map<string, string>();

  attachShadow(): NonNullable<FakeElement['shadowRoot']> {
    this.shadowRoot = { adoptedStyleSheets: [], replaceChildren: () => undefined };
    return this.shadowRoot;
  }
  getAttribute(name: string): string | null {
    return this.attributes.get(name) ?? null;
  }
  hasAttribute(name: string): boolean {
    return this.attributes.has(name);
  }
  setAttribute(name: string, value: string): void {
    this.changed(name, value);
  }
  removeAttribute(name: string): void {
    this.changed(name, null);
  }
  toggleAttribute(name: string, force?: boolean): boolean {
    const on = force ?? !this.hasAttribute(name);
    this.changed(name, on ? '' : null);
    return on;
  }
  getBoundingClientRect(): { width: number; height: number } {
    return { width: 300, height: 300 };
  }

  private changed(name: string, value: string | null): void {
    const old = this.getAttribute(name);
    if (value === null) this.attributes.delete(name);
    else this.attributes.set(name, value);
    const observed = (this.constructor as typeof FakeElement).observedAttributes;
    const callback = (this as { attributeChangedCallback?: (n: string, o: string | null, v: string | null) => void })
      .attributeChangedCallback;
    if (observed.includes(name)) callback?.call(this, name, old, value);
  }
}

/** A canvas whose `getContext` gives null: no WebGL. */
function fakeCanvas() {
  return {
    style: {},
    setAttribute: () => undefined,
    getContext: () => null,
    addEventListener: () => undefined,
    removeEventListener: () => undefined,
  };
}

/** Installs the fake page as globals (undo with vi.unstubAllGlobals and vi.resetModules). */
export function installFakeDom(): void {
  vi.stubGlobal('HTMLElement', FakeElement);
  vi.stubGlobal(
    'CSSStyleSheet',
    class {
      replaceSync(): void {}
    },
  );
  vi.stubGlobal('document', {
    visibilityState: 'visible',
    createElement: () => fakeCanvas(),
    addEventListener: () => undefined,
    removeEventListener: () => undefined,
  });
  // three's FileLoader reports download progress with it.
  vi.stubGlobal(
    'ProgressEvent',
    class extends Event {
      constructor(
        type: string,
        readonly init: { loaded?: number; total?: number } = {},
      ) {
        super(type);
      }
    },
  );
  vi.stubGlobal('requestAnimationFrame', () => 1);
  vi.stubGlobal('cancelAnimationFrame', () => undefined);
  vi.stubGlobal('devicePixelRatio', 1);
}

/** The element's next event of `type` (its `detail`). */
export function nextEvent<T>(
  target: EventTarget,
  type: string,
  accept: (detail: T) => boolean = () => true,
): Promise<T> {
  return new Promise((resolve) => {
    const listener = (event: Event) => {
      const detail = (event as CustomEvent<T>).detail;
      if (!accept(detail)) return;
      target.removeEventListener(type, listener);
      resolve(detail);
    };
    target.addEventListener(type, listener);
  });
}

import { readFileSync, readdirSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOT = resolve(dirname(new URL(import.meta.url).pathname), '../..');
const SRC = join(ROOT, 'src');

/** The layers of docs/DEVELOPING.md's "Import direction" block, top first: each line's names share a rank. */
function documentedLayers(): string[][] {
  const doc = readFileSync(join(ROOT, 'docs/DEVELOPING.md'), 'utf8');
  const block = /## Import direction[\s\S]*?```text\n([\s\S]*?)```/.exec(doc);
  if (!block) throw new Error('docs/DEVELOPING.md has no "Import direction" text block');
  return block[1]!
    .trim()
    .split('\n')
    .map((line) => line.trim().split(/\s+/));
}

/** The unit a src/ file belongs to: its top folder ('fap/') or, at the top of src/, its file name. */
function unitOf(file: string): string {
  const path = relative(SRC, file);
  return path.includes('/') ? `${path.split('/')[0]}/` : path;
}

function sourceFiles(dir: string): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((entry) => {
    const path = join(dir, entry.name);
    return entry.isDirectory() ? sourceFiles(path) : entry.name.endsWith('.ts') ? [path] : [];
  });
}

/** Relative imports and re-exports of `file` (static and `import()`), resolved to files. */
function importsOf(file: string): string[] {
  const code = readFileSync(file, 'utf8');
  const specifiers = [...code.matchAll(/(?:from|import)\s*\(?\s*'(\.[^'?]+)(?:\?[^']*)?'/g)].map((match) => match[1]!);
  return specifiers.map((specifier) => resolve(dirname(file), specifier));
}

describe('import direction (docs/DEVELOPING.md)', () => {
  const layers = documentedLayers();
  const rank = new Map(layers.flatMap((names, index) => names.map((name) => [name, index] as const)));
  const allowed = (from: string, to: string): boolean => to === from || rank.get(to)! < rank.get(from)!;

  it('places every folder and top-level file of src/ in the documented order', () => {
    const units = new Set(sourceFiles(SRC).map(unitOf));
    expect([...units].filter((unit) => !rank.has(unit))).toEqual([]);
  });

  it('has no import from a later layer, nor between two units of one layer', () => {
    const violations: string[] = [];
    for (const file of sourceFiles(SRC)) {
      const from = unitOf(file);
      for (const target of importsOf(file)) {
        if (!target.startsWith(SRC + '/')) continue;
        const to = unitOf(target);
        if (to === from) continue;
        if (!(rank.get(to)! < rank.get(from)!))
          violations.push(`${relative(ROOT, file)} imports ${relative(ROOT, target)}`);
      }
    }
    expect(violations).toEqual([]);
  });

  it('rejects the imports that once went backwards, and reads ?worker&url imports', () => {
    expect(allowed('audio/', 'inference/')).toBe(false); // audio/ once opened sources with inference/
    expect(allowed('speechface.ts', 'sources/')).toBe(true);
    expect(allowed('face/', 'speechface.ts')).toBe(true); // later layers may, if they ever need to
    expect(allowed('sources/', 'speechface.ts')).toBe(false);
    expect(importsOf(join(SRC, 'speechface.ts'))).toContain(join(SRC, 'audio/captureWorklet.ts'));
  });
});

import { readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';
import type { analyzeAudio, loadModel } from '../../src/index.ts';

const ROOT = resolve(dirname(new URL(import.meta.url).pathname), '../..');
const ENTRIES = {
  speechface: 'src/index.ts',
  'speechface/features': 'src/featuresEntry.ts',
  'speechface/element': 'src/element/index.ts',
} as const;

/** Every name (value or type) an entry module exports, as the TypeScript checker resolves `export *` and aliases. */
function realExports(entries: readonly string[]): Map<string, string[]> {
  const files = entries.map((entry) => join(ROOT, entry));
  const program = ts.createProgram(files, {
    allowImportingTsExtensions: true,
    noEmit: true,
    target: ts.ScriptTarget.ES2022,
    module: ts.ModuleKind.ESNext,
    moduleResolution: ts.ModuleResolutionKind.Bundler,
    types: [],
    skipLibCheck: true,
  });
  const checker = program.getTypeChecker();
  return new Map(
    files.map((file, i) => {
      const module = checker.getSymbolAtLocation(program.getSourceFile(file)!)!;
      return [
        entries[i]!,
        checker
          .getExportsOfModule(module)
          .map((symbol) => symbol.name)
          .sort(),
      ];
    }),
  );
}

/** The names listed in docs/exports.md under `## \`ENTRY\``, one `- \`name\` …` line each. */
function documentedExports(entry: string): string[] {
  const doc = readFileSync(join(ROOT, 'docs/exports.md'), 'utf8');
  const sections = doc.split(/^## /m);
  const section = sections.find((text) => text.startsWith(`\`${entry}\`\n`));
  if (!section) throw new Error(`docs/exports.md has no section "## \`${entry}\`"`);
  return [...section.matchAll(/^- `([A-Za-z0-9_$]+)`/gm)].map((match) => match[1]!).sort();
}

describe('docs/exports.md', () => {
  const real = realExports(Object.values(ENTRIES));

  for (const [entry, file] of Object.entries(ENTRIES)) {
    it(`lists exactly what the ${entry} entry (${file}) exports`, () => {
      const exported = real.get(file)!;
      const documented = documentedExports(entry);
      expect(exported.length).toBeGreaterThan(5);
      expect({ undocumented: exported.filter((name) => !documented.includes(name)) }).toEqual({ undocumented: [] });
      expect({ notExported: documented.filter((name) => !exported.includes(name)) }).toEqual({ notExported: [] });
    });
  }

  it('keeps internals out of the root entry', () => {
    const root = real.get(ENTRIES.speechface)!;
    for (const internal of ['besselI0', 'RealFft', 'roundHalfEven', 'PushTarget', 'BufferSource', 'openSource'])
      expect(root).not.toContain(internal);
  });

  it('types loadModel and analyzeAudio without the test seams of their modules (checked by tsc)', () => {
    // @ts-expect-error skipFeatureCheck is a seam of src/inference/loadModel.ts, not a public option
    const loadOptions: NonNullable<Parameters<typeof loadModel>[1]> = { skipFeatureCheck: true };
    type AnalyzeParameters = Parameters<typeof analyzeAudio>;
    const parameterCount: AnalyzeParameters['length'] = 3; // model, samples, sampleRateHz: no options (features)
    expect([loadOptions, parameterCount]).toHaveLength(2);
  });
});

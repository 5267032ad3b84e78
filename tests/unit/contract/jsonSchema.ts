// A test-only JSON Schema (Draft 2020-12) validator for the keywords training/speechface_training/sidecar.schema.json
// uses, so that the TypeScript suite reads the schema itself (the Python suite checks it with `jsonschema`; both
// suites assert the same verdict on every case of tests/fixtures/contract/sidecar-mutations.json). A keyword it does
// not implement throws, so the schema cannot grow a rule this checker silently skips. Not shipped: the runtime keeps
// its hand validation (src/inference/sidecar.ts).

type Schema = Record<string, unknown>;

const ANNOTATIONS = new Set(['$schema', '$id', 'title', 'description', '$comment', '$defs']);

function isRecord(value: unknown): value is Record<string, unknown> {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

function jsonEqual(a: unknown, b: unknown): boolean {
  if (Array.isArray(a) && Array.isArray(b)) return a.length === b.length && a.every((item, i) => jsonEqual(item, b[i]));
  if (isRecord(a) && isRecord(b)) {
    const keys = Object.keys(a);
    return keys.length === Object.keys(b).length && keys.every((key) => key in b && jsonEqual(a[key], b[key]));
  }
  return a === b;
}

function hasType(value: unknown, type: string): boolean {
  switch (type) {
    case 'object':
      return isRecord(value);
    case 'array':
      return Array.isArray(value);
    case 'string':
      return typeof value === 'string';
    case 'number':
      return typeof value === 'number';
    case 'integer':
      return typeof value === 'number' && Number.isInteger(value);
    case 'boolean':
      return typeof value === 'boolean';
    case 'null':
      return value === null;
    default:
      throw new Error(`jsonSchema: unknown type ${type}`);
  }
}

/** Whether `value` conforms to `schema`; `root` resolves "#/$defs/..." references. */
export function conforms(value: unknown, schema: unknown, root: Schema = schema as Schema): boolean {
  if (schema === true) return true;
  if (schema === false) return false;
  if (!isRecord(schema)) throw new Error('jsonSchema: a schema must be an object or a boolean');
  for (const [keyword, argument] of Object.entries(schema)) {
    if (ANNOTATIONS.has(keyword) || keyword === 'then') continue;
    if (!keywordHolds(keyword, argument, value, schema, root)) return false;
  }
  return true;
}

function keywordHolds(keyword: string, argument: unknown, value: unknown, schema: Schema, root: Schema): boolean {
  const numbers = typeof value === 'number';
  const strings = typeof value === 'string';
  const arrays = Array.isArray(value);
  const objects = isRecord(value);
  const limit = argument as number;
  switch (keyword) {
    case 'type':
      return (Array.isArray(argument) ? argument : [argument]).some((type) => hasType(value, type as string));
    case 'const':
      return jsonEqual(value, argument);
    case 'enum':
      return (argument as unknown[]).some((option) => jsonEqual(value, option));
    case '$ref': {
      const path = (argument as string).replace(/^#\//, '').split('/');
      const target = path.reduce<unknown>((node, part) => (node as Schema)[part], root);
      return conforms(value, target, root);
    }
    case 'oneOf':
      return (argument as unknown[]).filter((option) => conforms(value, option, root)).length === 1;
    case 'not':
      return !conforms(value, argument, root);
    case 'if':
      return !conforms(value, argument, root) || conforms(value, schema['then'] ?? true, root);
    case 'minimum':
      return !numbers || (value as number) >= limit;
    case 'maximum':
      return !numbers || (value as number) <= limit;
    case 'exclusiveMinimum':
      return !numbers || (value as number) > limit;
    case 'exclusiveMaximum':
      return !numbers || (value as number) < limit;
    case 'multipleOf':
      return !numbers || Number.isInteger((value as number) / limit);
    case 'minLength':
      return !strings || [...(value as string)].length >= limit;
    case 'maxLength':
      return !strings || [...(value as string)].length <= limit;
    case 'minItems':
      return !arrays || (value as unknown[]).length >= limit;
    case 'maxItems':
      return !arrays || (value as unknown[]).length <= limit;
    case 'uniqueItems': {
      if (!arrays || argument !== true) return true;
      const items = value as unknown[];
      return items.every((item, i) => items.findIndex((other) => jsonEqual(item, other)) === i);
    }
    case 'prefixItems':
      return (
        !arrays ||
        (argument as unknown[]).every(
          (item, i) => i >= (value as unknown[]).length || conforms((value as unknown[])[i], item, root),
        )
      );
    case 'items': {
      if (!arrays) return true;
      const start = Array.isArray(schema['prefixItems']) ? schema['prefixItems'].length : 0;
      return (value as unknown[]).slice(start).every((item) => conforms(item, argument, root));
    }
    case 'required':
      return !objects || (argument as string[]).every((name) => name in (value as Schema));
    case 'properties':
      return (
        !objects ||
        Object.entries(argument as Schema).every(
          ([name, property]) => !(name in (value as Schema)) || conforms((value as Schema)[name], property, root),
        )
      );
    case 'additionalProperties': {
      if (!objects) return true;
      const known = Object.keys((schema['properties'] as Schema | undefined) ?? {});
      return Object.keys(value as Schema)
        .filter((name) => !known.includes(name))
        .every((name) => conforms((value as Schema)[name], argument, root));
    }
    default:
      throw new Error(`jsonSchema: keyword "${keyword}" is not implemented by this test checker`);
  }
}

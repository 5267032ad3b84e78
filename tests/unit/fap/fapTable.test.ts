import { describe, expect, it } from 'vitest';
import { FAP_COUNT, FAP_TABLE, fapDefinition } from '../../../src/fap/index.ts';

describe('FAP_TABLE', () => {
  it('lists the 68 FAPs in order', () => {
    expect(FAP_TABLE).toHaveLength(FAP_COUNT);
    FAP_TABLE.forEach((definition, index) => expect(definition.fap).toBe(index + 1));
  });

  it('measures open_jaw in MNS, unidirectional, moving the chin point 2.1 down', () => {
    expect(fapDefinition(3)).toMatchObject({ name: 'open_jaw', fapu: 'MNS', direction: 'U', fdp: '2.1' });
  });

  it('rejects a FAP number out of range', () => {
    expect(() => fapDefinition(69)).toThrow(/1-68/);
  });
});

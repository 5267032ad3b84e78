export * from './fapTable.ts';
export * from './fapFrame.ts';

export * from './resample/index.ts';

// The public entry of speechface: everything a user imports comes from here.
export { VERSION } from './version.ts';
export * from './fap/index.ts';
export * from './features/index.ts';

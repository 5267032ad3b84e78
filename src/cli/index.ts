export * from './formatFrames.ts';
export * from './parseArguments.ts';
export * from './runCli.ts';

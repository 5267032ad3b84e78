import type { CliIo } from '../src/cli/runCli.ts';
import type { RunningProcess } from '../src/cli/ffmpegAudio.ts';

export function runProcess(command: string, args: readonly string[], env?: NodeJS.ProcessEnv): RunningProcess;
export function createNodeIo(options?: { env?: NodeJS.ProcessEnv }): CliIo & Required<Pick<CliIo, 'runProcess'>>;

// The entry of `node scripts/bench-inference.mjs`: the whole benchmark runs at this module's top level.
import { main } from './bench-inference.ts';

await main(process.argv[2] ?? 'both');

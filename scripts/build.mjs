// `npm run build`: the library bundle (Vite, library mode) and its type declarations (tsc) into dist/.
import { execFileSync } from 'node:child_process';
import { build } from 'vite';

await build({ configFile: new URL('../vite.lib.config.ts', import.meta.url).pathname, logLevel: 'warn' });
execFileSync('npx', ['tsc', '-p', 'tsconfig.build.json'], { stdio: 'inherit' });
console.log('build: dist/ written');

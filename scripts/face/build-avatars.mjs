// Writes public/avatars/arkit-face.glb and public/avatars/vrm-face.glb from the default face (see buildAvatars.ts).
// Run: node scripts/face/build-avatars.mjs

import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { createServer } from 'vite';

const root = new URL('../..', import.meta.url).pathname;
const server = await createServer({ configFile: false, root, logLevel: 'error', server: { middlewareMode: true } });
try {
  const { buildArkitAvatar, buildVrmStyleAvatar } = await server.ssrLoadModule('/scripts/face/buildAvatars.ts');
  const outDir = join(root, 'public/avatars');
  mkdirSync(outDir, { recursive: true });
  for (const [name, build] of [
    ['arkit-face.glb', buildArkitAvatar],
    ['vrm-face.glb', buildVrmStyleAvatar],
  ]) {
    const bytes = await build();
    writeFileSync(join(outDir, name), bytes);
    console.log(`wrote public/avatars/${name} (${(bytes.length / 1024).toFixed(0)} KiB)`);
  }
} finally {
  await server.close();
}

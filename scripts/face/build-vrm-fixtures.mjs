// Writes the avatar fixtures of tests/fixtures/avatars/ (see vrmFixtures.ts): a VRM 1.0 file, a VRM 0.x file and
// a glTF with ARKit-52 plus Oculus viseme morphs (Ready Player Me names). tests/unit/retarget/avatarFixtures.test.ts
// checks that the committed files are what this writes now.
// Run: node scripts/face/build-vrm-fixtures.mjs

import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { createServer } from 'vite';

const root = new URL('../..', import.meta.url).pathname;
const server = await createServer({ configFile: false, root, logLevel: 'error', server: { middlewareMode: true } });
try {
  const { AVATAR_FIXTURES } = await server.ssrLoadModule('/scripts/face/vrmFixtures.ts');
  const outDir = join(root, 'tests/fixtures/avatars');
  mkdirSync(outDir, { recursive: true });
  for (const [name, build] of Object.entries(AVATAR_FIXTURES)) {
    const bytes = build();
    writeFileSync(join(outDir, name), bytes);
    console.log(`wrote tests/fixtures/avatars/${name} (${(bytes.length / 1024).toFixed(1)} KiB)`);
  }
} finally {
  await server.close();
}

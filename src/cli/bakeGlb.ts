// A scene and its animation clips → glTF binary bytes, written by three.js's own GLTFExporter. In Node (20+),
// which has `Blob` but no `FileReader`, a minimal FileReader over `Blob.arrayBuffer()` is installed for the
// export call only and removed afterwards; where a FileReader exists (browsers) it is used as is. The exporter's
// console warnings are taken for the same call: a track it could not export is an error here (the bake would be
// incomplete), its notices (it normalises normals it finds a little off unit length) are dropped.
import type { AnimationClip, Object3D } from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { SpeechFaceError } from '../errors.ts';

/** What GLTFExporter uses of FileReader for a binary export: `readAsArrayBuffer(blob)`, then `onloadend`. */
class BlobArrayBufferReader {
  result: ArrayBuffer | null = null;
  error: unknown = null;
  onloadend: (() => void) | null = null;

  readAsArrayBuffer(blob: Blob): void {
    blob.arrayBuffer().then(
      (buffer) => {
        this.result = buffer;
        this.onloadend?.();
      },
      (error: unknown) => {
        this.error = error;
        this.onloadend?.();
      },
    );
  }
}

/** Exports `scene` with `clips` as one .glb (geometry, materials, skins, morph targets, the animations). */
export async function exportGlb(scene: Object3D, clips: readonly AnimationClip[]): Promise<Uint8Array> {
  const holder = globalThis as { FileReader?: unknown };
  const shimmed = holder.FileReader === undefined;
  if (shimmed) holder.FileReader = BlobArrayBufferReader;
  const consoleWarn = console.warn;
  const lost: string[] = [];
  console.warn = (...parts: unknown[]) => {
    if (/Could not export animation track/.test(String(parts[0]))) lost.push(String(parts[1]));
  };
  try {
    const result = await new GLTFExporter().parseAsync(scene, {
      binary: true,
      animations: [...clips],
      onlyVisible: false,
    });
    if (lost.length > 0) throw new Error(`it could not export the animation tracks ${lost.join(', ')}`);
    if (!(result instanceof ArrayBuffer)) throw new Error('GLTFExporter returned JSON for a binary export');
    return new Uint8Array(result);
  } catch (error) {
    throw new SpeechFaceError(
      'INVALID_OPTIONS',
      `three.js's GLTFExporter could not write the animated face: ${error instanceof Error ? error.message : String(error)}`,
      { cause: error },
    );
  } finally {
    console.warn = consoleWarn;
    if (shimmed) delete holder.FileReader;
  }
}

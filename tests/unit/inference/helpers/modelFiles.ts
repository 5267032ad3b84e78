// Models loaded in Node from a sidecar file and the ONNX files it names beside it, each loaded once per test file.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { loadModel, type LoadedModel } from '../../../../src/inference/loadModel.ts';

interface SidecarFiles {
  modelFile: string;
  sequence?: { modelFile: string };
}

/**
 * Loads each sidecar path once (`get`); `withSequence`: also its sequence model, as the runtime loads it by URL (else
 * the batch model alone). `dispose` frees every model loaded.
 */
export class ModelFiles {
  private readonly models = new Map<string, Promise<LoadedModel>>();

  constructor(private readonly withSequence: boolean) {}

  /** The model of the sidecar at `sidecarPath` (absolute), labelled `label` in its errors. */
  get(sidecarPath: string, label: string): Promise<LoadedModel> {
    let model = this.models.get(sidecarPath);
    if (!model) {
      const folder = dirname(sidecarPath);
      const sidecar = JSON.parse(readFileSync(sidecarPath, 'utf8')) as SidecarFiles;
      const sequence = this.withSequence ? sidecar.sequence : undefined;
      model = loadModel({
        sidecar,
        onnx: readFileSync(join(folder, sidecar.modelFile)),
        ...(sequence ? { sequenceOnnx: readFileSync(join(folder, sequence.modelFile)) } : {}),
        label,
      });
      this.models.set(sidecarPath, model);
    }
    return model;
  }

  async dispose(): Promise<void> {
    for (const model of this.models.values()) await (await model).dispose();
  }
}

// A minimal glTF 2.0 binary (GLB) writer: meshes with morph targets (mesh.extras.targetNames, as three.js's
// GLTFLoader reads them), vertex colours, PBR materials and a node tree. Enough for the test avatars and the
// retargeting tests; no textures, skins or animations.

export interface GlbPrimitive {
  /** [vertices, 3] */
  positions: Float32Array;
  /** [vertices, 3] */
  normals?: Float32Array;
  /** [vertices, 3] linear RGB */
  colors?: Float32Array;
  indices: Uint32Array;
  material: number;
  /** Morph targets, relative offsets: positions [vertices, 3], optional normals [vertices, 3]. */
  targets?: { positions: Float32Array; normals?: Float32Array }[];
}

export interface GlbScene {
  materials: {
    name: string;
    color: [number, number, number, number];
    roughness: number;
    metallic?: number;
    doubleSided?: boolean;
  }[];
  meshes: { name: string; primitives: GlbPrimitive[]; targetNames?: string[] }[];
  nodes: { name: string; mesh?: number; children?: number[]; translation?: [number, number, number] }[];
  /** Root node indices. */
  roots: number[];
  /** Free-form metadata stored in asset.extras. */
  extras?: Record<string, unknown>;
}

const FLOAT = 5126;
const UNSIGNED_INT = 5125;
const ARRAY_BUFFER = 34962;
const ELEMENT_ARRAY_BUFFER = 34963;

export function writeGlb(scene: GlbScene): Uint8Array {
  const chunks: Uint8Array[] = [];
  let byteLength = 0;
  const bufferViews: object[] = [];
  const accessors: object[] = [];
  const addView = (data: ArrayBufferView, target: number): number => {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const padding = (4 - (byteLength % 4)) % 4;
    if (padding) {
      chunks.push(new Uint8Array(padding));
      byteLength += padding;
    }
    bufferViews.push({ buffer: 0, byteOffset: byteLength, byteLength: bytes.byteLength, target });
    chunks.push(bytes);
    byteLength += bytes.byteLength;
    return bufferViews.length - 1;
  };
  const addVec3 = (data: Float32Array, withBounds: boolean): number => {
    const count = data.length / 3;
    const accessor: Record<string, unknown> = {
      bufferView: addView(data, ARRAY_BUFFER),
      componentType: FLOAT,
      count,
      type: 'VEC3',
    };
    if (withBounds) {
      const min = [Infinity, Infinity, Infinity];
      const max = [-Infinity, -Infinity, -Infinity];
      for (let i = 0; i < data.length; i++) {
        min[i % 3] = Math.min(min[i % 3]!, data[i]!);
        max[i % 3] = Math.max(max[i % 3]!, data[i]!);
      }
      accessor.min = count > 0 ? min : [0, 0, 0];
      accessor.max = count > 0 ? max : [0, 0, 0];
    }
    accessors.push(accessor);
    return accessors.length - 1;
  };
  const meshes = scene.meshes.map((mesh) => ({
    name: mesh.name,
    primitives: mesh.primitives.map((primitive) => {
      const attributes: Record<string, number> = { POSITION: addVec3(primitive.positions, true) };
      if (primitive.normals) attributes.NORMAL = addVec3(primitive.normals, false);
      if (primitive.colors) attributes.COLOR_0 = addVec3(primitive.colors, false);
      accessors.push({
        bufferView: addView(primitive.indices, ELEMENT_ARRAY_BUFFER),
        componentType: UNSIGNED_INT,
        count: primitive.indices.length,
        type: 'SCALAR',
      });
      const indices = accessors.length - 1;
      const targets = primitive.targets?.map((target) => {
        const entry: Record<string, number> = { POSITION: addVec3(target.positions, true) };
        if (target.normals) entry.NORMAL = addVec3(target.normals, false);
        return entry;
      });
      return { attributes, indices, material: primitive.material, ...(targets ? { targets } : {}) };
    }),
    ...(mesh.targetNames ? { extras: { targetNames: mesh.targetNames }, weights: mesh.targetNames.map(() => 0) } : {}),
  }));
  const json = {
    asset: {
      version: '2.0',
      generator: 'speechface scripts/face/glbWriter.ts',
      ...(scene.extras ? { extras: scene.extras } : {}),
    },
    scene: 0,
    scenes: [{ nodes: scene.roots }],
    nodes: scene.nodes.map((node) => ({
      name: node.name,
      ...(node.mesh !== undefined ? { mesh: node.mesh } : {}),
      ...(node.children?.length ? { children: node.children } : {}),
      ...(node.translation ? { translation: node.translation } : {}),
    })),
    meshes,
    materials: scene.materials.map((material) => ({
      name: material.name,
      pbrMetallicRoughness: {
        baseColorFactor: material.color,
        metallicFactor: material.metallic ?? 0,
        roughnessFactor: material.roughness,
      },
      ...(material.doubleSided ? { doubleSided: true } : {}),
    })),
    accessors,
    bufferViews,
    buffers: [{ byteLength: align4(byteLength) }],
  };
  const jsonBytes = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = align4(jsonBytes.length);
  const binLength = align4(byteLength);
  const total = 12 + 8 + jsonLength + 8 + binLength;
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true); // 'glTF'
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonLength, true);
  view.setUint32(16, 0x4e4f534a, true); // 'JSON'
  out.set(jsonBytes, 20);
  out.fill(0x20, 20 + jsonBytes.length, 20 + jsonLength); // JSON pads with spaces
  const binStart = 20 + jsonLength;
  view.setUint32(binStart, binLength, true);
  view.setUint32(binStart + 4, 0x004e4942, true); // 'BIN\0'
  let offset = binStart + 8;
  for (const chunk of chunks) {
    out.set(chunk, offset);
    offset += chunk.byteLength;
  }
  return out;
}

function align4(value: number): number {
  return Math.ceil(value / 4) * 4;
}

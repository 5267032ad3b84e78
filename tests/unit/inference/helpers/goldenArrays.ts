// The golden files' arrays (tests/fixtures/golden/README.md): `{dtype: "float32", shape, data: base64}`.

export interface StoredArray {
  dtype: 'float32';
  shape: number[];
  data: string;
}

/** The array's values, row-major. */
export function decodeArray(array: StoredArray): Float32Array {
  const bytes = Buffer.from(array.data, 'base64');
  return new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
}

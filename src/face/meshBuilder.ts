// A small accumulator for the head's geometry: vertices with a role and a source, triangles in material groups.
// The FAP displacement fields and the skin weights are functions of a vertex's neutral position and role, so
// every part added here (skull, lips, mouth, teeth) deforms with the face without hand-painted weights.

/** What a vertex belongs to; decides which FAP fields and which bones can move it. */
export const VERTEX_ROLES = {
  face: 0, // the MediaPipe canonical face's own landmarks
  skull: 1, // back and top of the head, closed behind the face's silhouette
  lipRoll: 2, // the inner surface of the lips, behind the inner lip contour
  eyeRim: 3, // the lid's thickness, behind the eye contour
  mouthUpper: 4, // the cavity's roof and upper teeth: fixed to the head
  mouthLower: 5, // the cavity's floor and lower teeth: move with the jaw
  tongue: 6,
  neck: 7,
  torso: 8,
  ear: 9,
  hair: 10,
} as const;
export type VertexRole = (typeof VERTEX_ROLES)[keyof typeof VERTEX_ROLES];

/** Material slots of the head mesh, in the order of `FaceMaterials`. */
export const MATERIAL_SLOTS = { skin: 0, mouth: 1, teeth: 2, tongue: 3, hair: 4, clothes: 5, lips: 6 } as const;
export type MaterialSlot = (typeof MATERIAL_SLOTS)[keyof typeof MATERIAL_SLOTS];

/** The direction a surface should face at a point (its outside). */
export type Facing = (point: [number, number, number]) => readonly [number, number, number];

/** Faces away from `centre`. */
export function awayFrom(centre: readonly [number, number, number]): Facing {
  return (p) => [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
}

/** Faces towards `centre`. */
export function towards(centre: readonly [number, number, number]): Facing {
  return (p) => [centre[0] - p[0], centre[1] - p[1], centre[2] - p[2]];
}

export class MeshBuilder {
  /** [vertices, 3] flattened, cm. */
  readonly positions: number[] = [];
  readonly roles: VertexRole[] = [];
  /**
   * The vertex whose FAP displacement a vertex copies (itself for most); lets the lip and lid thickness follow
   * their contour exactly.
   */
  readonly fieldSources: number[] = [];
  /** How much of its source's FAP displacement a vertex takes (1 for most; less deeper inside the mouth). */
  readonly fieldScales: number[] = [];
  /** [vertices, 3] flattened, linear RGB 0..1. */
  readonly colors: number[] = [];
  private readonly trianglesBySlot = new Map<MaterialSlot, number[]>();

  get vertexCount(): number {
    return this.roles.length;
  }

  addVertex(
    x: number,
    y: number,
    z: number,
    role: VertexRole,
    options: { fieldSource?: number; fieldScale?: number; color?: readonly [number, number, number] } = {},
  ): number {
    const index = this.roles.length;
    this.positions.push(x, y, z);
    this.roles.push(role);
    this.fieldSources.push(options.fieldSource ?? index);
    this.fieldScales.push(options.fieldScale ?? 1);
    const color = options.color ?? [1, 1, 1];
    this.colors.push(color[0], color[1], color[2]);
    return index;
  }

  position(index: number): [number, number, number] {
    return [this.positions[3 * index]!, this.positions[3 * index + 1]!, this.positions[3 * index + 2]!];
  }

  setColor(index: number, color: readonly [number, number, number]): void {
    this.colors[3 * index] = color[0];
    this.colors[3 * index + 1] = color[1];
    this.colors[3 * index + 2] = color[2];
  }

  /** Adds a triangle, counter-clockwise seen from the side it faces. */
  addTriangle(slot: MaterialSlot, a: number, b: number, c: number): void {
    let list = this.trianglesBySlot.get(slot);
    if (!list) {
      list = [];
      this.trianglesBySlot.set(slot, list);
    }
    list.push(a, b, c);
  }

  /** Adds triangle a-b-c wound so that its normal points along `facing(centroid)`. */
  addFacingTriangle(slot: MaterialSlot, a: number, b: number, c: number, facing: Facing): void {
    const pa = this.position(a);
    const pb = this.position(b);
    const pc = this.position(c);
    const e1 = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
    const e2 = [pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]];
    const normal = [
      e1[1]! * e2[2]! - e1[2]! * e2[1]!,
      e1[2]! * e2[0]! - e1[0]! * e2[2]!,
      e1[0]! * e2[1]! - e1[1]! * e2[0]!,
    ];
    const centroid: [number, number, number] = [
      (pa[0] + pb[0] + pc[0]) / 3,
      (pa[1] + pb[1] + pc[1]) / 3,
      (pa[2] + pb[2] + pc[2]) / 3,
    ];
    const wanted = facing(centroid);
    const agrees = normal[0]! * wanted[0] + normal[1]! * wanted[1] + normal[2]! * wanted[2] >= 0;
    if (agrees) this.addTriangle(slot, a, b, c);
    else this.addTriangle(slot, a, c, b);
  }

  /** Joins two rings of equal length with quads facing along `facing`; `closed` joins the last to the first. */
  bridgeRings(
    slot: MaterialSlot,
    from: readonly number[],
    to: readonly number[],
    closed: boolean,
    facing: Facing,
  ): void {
    if (from.length !== to.length) throw new Error(`rings differ in length: ${from.length} vs ${to.length}`);
    const count = closed ? from.length : from.length - 1;
    for (let i = 0; i < count; i++) {
      const j = (i + 1) % from.length;
      this.addFacingTriangle(slot, from[i]!, to[i]!, to[j]!, facing);
      this.addFacingTriangle(slot, from[i]!, to[j]!, from[j]!, facing);
    }
  }

  /** Closes a ring with a fan to the vertex `centre`, facing along `facing`. */
  capRing(slot: MaterialSlot, ring: readonly number[], centre: number, closed: boolean, facing: Facing): void {
    const count = closed ? ring.length : ring.length - 1;
    for (let i = 0; i < count; i++)
      this.addFacingTriangle(slot, ring[i]!, ring[(i + 1) % ring.length]!, centre, facing);
  }

  /** Triangle indices grouped by material slot, and the groups' [start, count, slot]. */
  indexGroups(): { indices: number[]; groups: { start: number; count: number; slot: MaterialSlot }[] } {
    const indices: number[] = [];
    const groups: { start: number; count: number; slot: MaterialSlot }[] = [];
    const slots = [...this.trianglesBySlot.keys()].sort((a, b) => a - b);
    for (const slot of slots) {
      const list = this.trianglesBySlot.get(slot)!;
      groups.push({ start: indices.length, count: list.length, slot });
      for (const index of list) indices.push(index);
    }
    return { indices, groups };
  }
}

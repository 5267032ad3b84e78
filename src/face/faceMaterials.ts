// Default materials of the head: physically based, vertex-coloured where the mesh carries colour.

import { Color, DoubleSide, MeshStandardMaterial, type ColorRepresentation, type Material } from 'three';

export interface FaceColours {
  skinColor?: ColorRepresentation;
  lipColor?: ColorRepresentation;
  irisColor?: ColorRepresentation;
  hairColor?: ColorRepresentation;
  clothesColor?: ColorRepresentation;
}

export interface FaceMaterials {
  /** Indexed by MATERIAL_SLOTS: skin, mouth, teeth, tongue, hair, clothes, lips. */
  readonly headSlots: Material[];
  readonly eye: MeshStandardMaterial;
  readonly pupil: MeshStandardMaterial;
  readonly irisColour: Color;
  dispose(): void;
}

export const DEFAULT_FACE_COLOURS = {
  skinColor: '#e0ac90',
  lipColor: '#b8655f',
  irisColor: '#4a6d8c',
  hairColor: '#3b2a20',
  clothesColor: '#39506b',
} as const;

export function createFaceMaterials(colours: FaceColours = {}): FaceMaterials {
  const pick = (key: keyof FaceColours): Color => new Color(colours[key] ?? DEFAULT_FACE_COLOURS[key]);
  const skin = new MeshStandardMaterial({ color: pick('skinColor'), roughness: 0.62, vertexColors: true });
  skin.name = 'skin';
  const lips = new MeshStandardMaterial({ color: pick('lipColor'), roughness: 0.45, side: DoubleSide });
  lips.name = 'lips';
  const mouth = new MeshStandardMaterial({ color: '#4a1616', roughness: 0.9, side: DoubleSide });
  mouth.name = 'mouth';
  const teeth = new MeshStandardMaterial({ color: '#f1ece2', roughness: 0.35, vertexColors: true, side: DoubleSide });
  teeth.name = 'teeth';
  const tongue = new MeshStandardMaterial({ color: '#b4555a', roughness: 0.55 });
  tongue.name = 'tongue';
  const hair = new MeshStandardMaterial({ color: pick('hairColor'), roughness: 0.8, side: DoubleSide });
  hair.name = 'hair';
  const clothes = new MeshStandardMaterial({ color: pick('clothesColor'), roughness: 0.85 });
  clothes.name = 'clothes';
  const eye = new MeshStandardMaterial({ color: '#ffffff', roughness: 0.12, vertexColors: true });
  eye.name = 'eye';
  const pupil = new MeshStandardMaterial({ color: '#050505', roughness: 0.1 });
  pupil.name = 'pupil';
  const headSlots: Material[] = [skin, mouth, teeth, tongue, hair, clothes, lips];
  return {
    headSlots,
    eye,
    pupil,
    irisColour: pick('irisColor'),
    dispose: () => {
      for (const material of [...headSlots, eye, pupil]) material.dispose();
    },
  };
}

// An eyeball: a sphere whose front pole looks along +z, coloured white, iris and pupil by vertex colours, with
// a separate black pupil disc that FAPs 29/30 scale. Lengths in cm.

import { BufferGeometry, CircleGeometry, Color, Float32BufferAttribute, Group, Mesh } from 'three';
import type { FaceMaterials } from './faceMaterials.ts';
import type { HeadLayout } from './headGeometry.ts';
import type { Vec3 } from './landmarkGeometry.ts';

export interface EyeParts {
  /** Rotates about the eyeball's centre (FAPs 23-26). */
  readonly pivot: Group;
  readonly eyeball: Mesh;
  readonly pupil: Mesh;
  /** Neutral pupil diameter, cm: a third of the iris (the MPEG-4 neutral face). */
  readonly pupilDiameter: number;
}

/** Latitude rings from the front pole, radians: dense at the iris's edges so they stay crisp. */
function latitudes(irisAngle: number, pupilAngle: number): number[] {
  const rings = [0, pupilAngle * 0.5, pupilAngle, (pupilAngle + irisAngle) / 2, irisAngle * 0.92, irisAngle];
  rings.push(irisAngle + 0.04, irisAngle + 0.12);
  for (let angle = irisAngle + 0.3; angle < Math.PI - 0.05; angle += 0.3) rings.push(angle);
  rings.push(Math.PI);
  return rings;
}

function eyeballGeometry(radius: number, irisRadius: number, irisColour: Color, seed: number): BufferGeometry {
  const irisAngle = Math.asin(irisRadius / radius);
  const pupilAngle = Math.asin(irisRadius / 3 / radius);
  const rings = latitudes(irisAngle, pupilAngle);
  const segments = 48;
  const positions: number[] = [];
  const colours: number[] = [];
  const indices: number[] = [];
  const sclera = new Color(0.93, 0.91, 0.88);
  const scleraBack = new Color(0.85, 0.7, 0.68);
  const limbus = irisColour.clone().multiplyScalar(0.35);
  const inner = irisColour.clone().lerp(new Color(0.75, 0.6, 0.3), 0.35);
  const colour = new Color();
  rings.forEach((polar, r) => {
    for (let s = 0; s <= segments; s++) {
      const azimuth = (s / segments) * Math.PI * 2;
      positions.push(
        radius * Math.sin(polar) * Math.cos(azimuth),
        radius * Math.sin(polar) * Math.sin(azimuth),
        radius * Math.cos(polar),
      );
      // Iris fibres: a little brightness noise per azimuth, fixed by the seed.
      const fibre = 0.85 + 0.3 * fract(Math.sin((s % segments) * 12.9898 + seed * 78.233) * 43758.5453);
      if (polar <= pupilAngle * 0.999) colour.setRGB(0.02, 0.02, 0.02);
      else if (polar < irisAngle * 0.999) {
        const t = (polar - pupilAngle) / (irisAngle - pupilAngle);
        colour
          .copy(inner)
          .lerp(irisColour, Math.min(1, t * 1.6))
          .lerp(limbus, Math.max(0, (t - 0.75) / 0.25));
        colour.multiplyScalar(fibre);
      } else if (polar <= irisAngle * 1.001) colour.copy(limbus);
      else colour.copy(sclera).lerp(scleraBack, Math.min(1, (polar - irisAngle) / 1.6));
      colours.push(colour.r, colour.g, colour.b);
    }
    if (r === 0) return;
    const previous = (r - 1) * (segments + 1);
    const current = r * (segments + 1);
    for (let s = 0; s < segments; s++) {
      indices.push(previous + s, current + s, current + s + 1);
      indices.push(previous + s, current + s + 1, previous + s + 1);
    }
  });
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new Float32BufferAttribute(positions, 3));
  geometry.setAttribute('color', new Float32BufferAttribute(colours, 3));
  geometry.setIndex(indices);
  geometry.computeVertexNormals();
  return geometry;
}

function fract(value: number): number {
  return value - Math.floor(value);
}

export function buildEye(centre: Vec3, layout: HeadLayout, materials: FaceMaterials, side: 'left' | 'right'): EyeParts {
  const pivot = new Group();
  pivot.name = `${side}Eye`;
  pivot.position.fromArray(centre);
  const eyeball = new Mesh(
    eyeballGeometry(layout.eyeRadius, layout.irisRadius, materials.irisColour, side === 'left' ? 1 : 2),
    materials.eye,
  );
  eyeball.name = `${side}Eyeball`;
  const pupilDiameter = (2 * layout.irisRadius) / 3;
  const pupil = new Mesh(new CircleGeometry(pupilDiameter / 2, 32), materials.pupil);
  pupil.name = `${side}Pupil`;
  // Just in front of the sphere's pole, so it covers the dark centre however it is scaled.
  pupil.position.z = layout.eyeRadius + 0.004;
  pivot.add(eyeball, pupil);
  return { pivot, eyeball, pupil, pupilDiameter };
}

// A lighting rig that suits the default face: warm key from the upper left, cool fill from the right, a rim
// light from behind, and a soft sky/ground ambient. Optional: the face works under any lights.

import { DirectionalLight, Group, HemisphereLight } from 'three';

export function createFaceLights(): Group {
  const lights = new Group();
  lights.name = 'FaceLights';
  const ambient = new HemisphereLight('#fff4ea', '#3a3040', 1.1);
  const key = new DirectionalLight('#fff1e0', 2.4);
  key.position.set(-0.6, 0.7, 1.0);
  const fill = new DirectionalLight('#dfe8ff', 0.9);
  fill.position.set(0.9, 0.1, 0.7);
  const rim = new DirectionalLight('#ffffff', 1.4);
  rim.position.set(0.3, 0.6, -1.0);
  lights.add(ambient, key, fill, rim);
  return lights;
}

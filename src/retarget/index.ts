export { AvatarBinding, type AvatarBindingOptions } from './AvatarBinding.ts';
export { ARKIT_BLENDSHAPES, ARKIT_FAP_SIGNATURES, type ArkitBlendshape } from './arkitShapes.ts';
export { BoundedLeastSquares } from './boundedLeastSquares.ts';
export { ARKIT_REGIONS, FapToArkit, type ArkitWeights } from './fapToArkit.ts';
export { FapToVisemes } from './fapToVisemes.ts';
export {
  AVATAR_CONVENTIONS,
  OCULUS_VISEMES,
  VRM0_NAMES,
  VRM1_PRESETS,
  conventionNames,
  detectConvention,
  normalizeMorphName,
  type AvatarConvention,
  type Vrm1Preset,
} from './nameConventions.ts';

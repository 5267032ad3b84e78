export { AvatarBinding, type AvatarBindingOptions, type VrmBindingOptions } from './AvatarBinding.ts';
export { AvatarTarget, type AvatarMouth, type AvatarTargetOptions } from './avatarTarget.ts';
export { VrmTarget, type VrmExpressionManagerLike, type VrmLike, type VrmTargetOptions } from './vrmTarget.ts';
export { ARKIT_BLENDSHAPES, ARKIT_FAP_SIGNATURES, type ArkitBlendshape } from './arkitShapes.ts';
export { FapToArkit, type ArkitWeights } from './fapToArkit.ts';
export { FapToVisemes } from './fapToVisemes.ts';
export {
  AVATAR_CONVENTIONS,
  OCULUS_VISEMES,
  VRM0_NAMES,
  VRM1_PRESETS,
  detectConvention,
  type AvatarConvention,
  type Vrm1Preset,
} from './nameConventions.ts';

// FAP 2: the six MPEG-4 expressions (NOTES.md section 2, visage's descriptions), as low-level FAP presets at
// full intensity. Hand-tuned on the default face.

import { addPreset, expandLipPreset, symmetric, type FapPreset } from './fapPreset.ts';
import type { FapValues } from './fapFrame.ts';

export const EXPRESSIONS = ['neutral', 'joy', 'sadness', 'anger', 'fear', 'disgust', 'surprise'] as const;
export type ExpressionName = (typeof EXPRESSIONS)[number];

export const EXPRESSION_PRESETS: Readonly<Record<ExpressionName, FapPreset>> = {
  neutral: {},
  // Corners pulled back and up, cheeks lifted, lower lids up, mouth slightly open.
  joy: symmetric(
    expandLipPreset({ 12: 300, 59: 340, 6: 200, 53: 230, 41: 260, 21: 170, 3: 90, 4: -90, 5: -140, 31: 40, 33: 40 }),
  ),
  // Inner brows bent up, lids lowered, corners down, chin raised.
  sadness: symmetric(
    expandLipPreset({ 31: 260, 33: 60, 35: -110, 37: 70, 19: 260, 12: -200, 59: -230, 18: 160, 5: 40 }),
  ),
  // Brows down and together, eyes wide, lips pressed.
  anger: symmetric({ 31: -190, 33: -150, 35: -30, 37: 60, 19: -150, 21: 180, 51: 130, 52: 130, 12: -80, 61: 90 }),
  // Brows raised and together, upper lids wide, jaw dropped, corners stretched.
  fear: symmetric(
    expandLipPreset({ 31: 360, 33: 240, 35: 100, 37: 160, 19: -300, 3: 260, 4: -90, 5: -260, 6: 200, 12: -100 }),
  ),
  // Upper lip raised (more on the left), nose wrinkled, brows lowered.
  disgust: symmetric({
    4: -250,
    8: -320,
    9: -200,
    51: -220,
    55: -330,
    56: -200,
    61: 110,
    63: 90,
    31: -150,
    33: -100,
    21: 200,
    12: -130,
    5: 50,
  }),
  // Brows raised, upper lids wide, jaw open.
  surprise: symmetric(expandLipPreset({ 31: 450, 33: 420, 35: 320, 19: -350, 3: 520, 4: -110, 5: -560, 6: -80 })),
};

export function expressionName(expression: number | ExpressionName): ExpressionName {
  if (typeof expression === 'number') {
    const name = EXPRESSIONS[expression];
    if (!Number.isInteger(expression) || !name) {
      throw new RangeError(`expression ${expression} does not exist: MPEG-4 expressions are numbered 0-6`);
    }
    return name;
  }
  if (!(EXPRESSIONS as readonly string[]).includes(expression)) {
    throw new RangeError(`unknown expression '${String(expression)}': use one of ${EXPRESSIONS.join(', ')}`);
  }
  return expression;
}

/**
 * FAP 2's blend: two expressions with intensities in 0..63 each (expression_intensity1/2), 63 = full. Adds the
 * result to `target`.
 */
export function addExpressionBlend(
  target: FapValues,
  first: number | ExpressionName,
  firstIntensity: number,
  second: number | ExpressionName = 'neutral',
  secondIntensity = 0,
): FapValues {
  const clamp = (intensity: number): number => Math.min(63, Math.max(0, intensity)) / 63;
  addPreset(target, EXPRESSION_PRESETS[expressionName(first)], clamp(firstIntensity));
  addPreset(target, EXPRESSION_PRESETS[expressionName(second)], clamp(secondIntensity));
  return target;
}

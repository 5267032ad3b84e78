// `--format` → the text writer for it.
import { csvText, jsonText, type FrameText, type FramesMeta } from './formatFrames.ts';
import { liveLinkFaceCsvText } from './liveLinkFaceCsv.ts';
import type { OutputFormat } from './parseArguments.ts';
import { rhubarbJsonText, rhubarbTsvText } from './rhubarbCues.ts';
import { visemesJsonText } from './visemesJson.ts';

/** @param faps the model's output FAPs (the csv/json columns) */
export function frameTextFor(format: OutputFormat, faps: readonly number[], meta: FramesMeta): FrameText {
  switch (format) {
    case 'csv':
      return csvText(faps);
    case 'json':
      return jsonText(faps, meta);
    case 'arkit-csv':
      return liveLinkFaceCsvText();
    case 'visemes':
      return visemesJsonText(meta);
    case 'rhubarb':
      return rhubarbJsonText(meta);
    case 'rhubarb-tsv':
      return rhubarbTsvText(meta);
  }
}

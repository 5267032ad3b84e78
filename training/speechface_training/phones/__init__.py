"""Speech with phone timings from many voices: synthetic voices with exact timings (Festival), pocketsphinx
alignment of recorded speech (GRID s1, LibriSpeech), and the fixed split of speakers and voices.

- `timing`: the phone segment, its TSV file, the phone classes the closure metrics use;
- `festival`: sentences → WAV + exact phone timings from Festival's Segment relation, cached and resumable;
- `sphinx`: pocketsphinx forced alignment of known words, and recognition then alignment;
- `agreement`: how closely an alignment matches exact timings (boundary error, midpoint labels);
- `corpora`: GRID s1 sentences and LibriSpeech utterances, aligned into a resumable cache;
- `voice_split`: the written split by speaker and by voice (`reference/voice-split.tsv`).
"""

"""FAPs from talking-face video: decoding, face-mesh tracking, head-pose removal, FAPU, landmark→FAP conversion,
and the prepared-dataset format (see `prepared_dataset`)."""

from speechface_training.video.prepared_dataset import (
    FAPU_NAMES,
    FORMAT_VERSION,
    PreparedClip,
    PreparedDatasetError,
    iter_prepared,
    load_prepared_clip,
    read_manifest,
)

__all__ = [
    "FAPU_NAMES",
    "FORMAT_VERSION",
    "PreparedClip",
    "PreparedDatasetError",
    "iter_prepared",
    "load_prepared_clip",
    "read_manifest",
]

"""speechface training: from talking-face video to an ONNX speech-to-FAP model with its JSON sidecar."""

__version__ = "0.1.0"

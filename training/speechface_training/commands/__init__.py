"""One module per command-line command; see `speechface_training.cli`."""

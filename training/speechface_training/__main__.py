"""`python -m speechface_training <command>`: see `cli.py`."""

from speechface_training.cli import main

raise SystemExit(main())

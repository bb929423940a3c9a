"""``python -m passo`` runs the CLI."""

import sys

from passo.cli import main

sys.exit(main())

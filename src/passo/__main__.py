"""``python -m passo`` runs the CLI."""

import sys

try:
    from passo.cli import main
except KeyboardInterrupt:  # Ctrl-C while Python was still importing: nothing was done
    print("passo: interrupted; nothing was written", file=sys.stderr)
    sys.exit(130)

sys.exit(main())

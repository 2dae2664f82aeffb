"""``python -m flexure``: the ``flexure`` command."""

from flexure.cli import main

raise SystemExit(main())

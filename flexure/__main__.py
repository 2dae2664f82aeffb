"""``python -m flexure``: the ``flexure`` command."""

from flexure.cli import run

run()

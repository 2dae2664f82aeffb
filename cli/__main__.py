import sys

from flexure.cli._app import main

sys.exit(main())

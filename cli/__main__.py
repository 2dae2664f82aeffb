import sys

from cli._app import main

sys.exit(main())

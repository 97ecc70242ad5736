import sys

from pnc.cli import main

sys.exit(main())

import sys

from pnc.__main__ import main

sys.exit(main())

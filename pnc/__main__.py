"""The `pnc` command: `python -m pnc`, and the console script pyproject.toml installs.

Only a pnc process turns on pnc.classcache (the dataclass methods kept
compiled across processes): it must come before pnc.cli defines the first
of pnc's dataclasses, and a program that merely imports pnc keeps the
dataclasses module as Python made it.
"""

import sys


def main() -> int:
    from pnc import classcache

    classcache.install()
    from pnc.cli import main as run_command

    return run_command()


if __name__ == "__main__":
    sys.exit(main())

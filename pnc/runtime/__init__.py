"""pnc's runtimes, as real source files: `engine.py` (Python, standard
library only) and the C engine `pnc_engine.h` / `pnc_engine.c`.

They import nothing from pnc: the generated controllers include them
verbatim, and `pnc simulate` runs `engine.py` as a module over the same IR.
"""

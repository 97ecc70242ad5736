"""pnc's runtimes, as real source files: `engine.py` (Python, standard
library only), the C engine `pnc_engine.h` / `pnc_engine.c` and the C
trace program `pnc_trace.h` / `pnc_trace.c`.

They import nothing from pnc: the generated controllers include them
verbatim, and `pnc simulate` runs `engine.py` as a module over the same IR.
"""

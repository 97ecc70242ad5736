"""pnc: a Petri-net model compiler.

The pipeline, one module per phase (see docs/architecture in README):

    parse  -> pnc.parse      text (pnc DSL, GPenSIM .m, PNML) to the typed model
    check  -> pnc.validate   names, types, structure; warnings
    model  -> pnc.model      frozen dataclasses, every element with its source span
    net    -> pnc.net        the flat P/T net and the one firing rule everything uses
    analyse-> pnc.analyse    reachability, coverability, liveness, invariants
    simulate> pnc.simulate   the reference timed simulator
    lower  -> pnc.lower      tables for the code generators (needs the analysed bounds)
    emit   -> pnc.generate   Python controller and C header from templates/
"""

__version__ = "0.1.0"

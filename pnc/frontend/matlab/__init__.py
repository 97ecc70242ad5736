"""A reader for the MATLAB that GPenSIM models are written in.

- `lexer`: MATLAB's tokens, with its context rules (a quote is a string or a
  transpose, a space inside `[...]`/`{...}` separates elements, `...`
  continues a line, `%{ ... %}` is a block comment);
- `parser`: statements and expressions as located syntax nodes (`syntax`);
- `operations`: MATLAB's arithmetic, concatenation and indexing on values;
- `interpret`: runs the part of a model that MATLAB runs before the simulation
  (DEF files, the main simulation file) on constants, with GPenSIM's own
  functions (`pnstruct`, `initialdynamics`, `gpensim`) recorded, not run.

Nothing here knows Petri nets; pnc.frontend.gpensim turns what is read into a
pnc model, and translates the processor files.
"""

"""The Jinja2 environment of every generated file (templates/).

StrictUndefined, so a template that names a value the back end did not
compute fails loudly instead of printing nothing.
"""

from __future__ import annotations

import jinja2

from pnc.resources import data_dir


def template_environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(data_dir("templates"))),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
        keep_trailing_newline=True, autoescape=False)

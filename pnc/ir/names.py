"""Model names -> safe identifiers and escaped text, one function per target.

Model names may be anything but a quote and a newline (`'pHNa+'`, `'x*/y'`),
so nothing from the model is ever pasted into generated code:

- identifiers come from a `Namer`, one per namespace: punctuation is spelt
  out (`+` -> `plus`), keywords, builtins, dunders and reserved spellings
  get a suffix, and two names that mangle alike are told apart by a counter
  in first-come order.  Feed names in model order and the result is
  deterministic and collision-free;
- file names derived from model names (`pnc draw`'s module pictures,
  `pnc convert -o DIR`) come from `file_stem`, built on the same spelling;
- strings go through `c_string` / `python_string`, comments through
  `c_comment` / `python_comment`, which cannot end the comment early.
"""

from __future__ import annotations

import builtins
import hashlib
import keyword
import re

_SPELLED = {"+": "plus", "-": "minus", "*": "star", "/": "slash", ".": "dot", " ": "_", "&": "and",
            "|": "or", "<": "lt", ">": "gt", "=": "eq", "!": "not", "%": "pct", "#": "hash",
            "@": "at", "$": "dollar", "^": "hat", "~": "tilde", ":": "colon", ",": "comma",
            ";": "semi", "?": "q", '"': "dq", "\\": "bs", "(": "lp", ")": "rp", "[": "lb",
            "]": "rb", "{": "lc", "}": "rc"}

C_KEYWORDS = frozenset("""auto break case char const continue default do double else enum extern float for goto
if inline int long register restrict return short signed sizeof static struct switch typedef union unsigned
void volatile while _Bool _Complex _Imaginary bool true false NULL main errno assert offsetof
int8_t int16_t int32_t int64_t uint8_t uint16_t uint32_t uint64_t size_t""".split())

PYTHON_RESERVED = frozenset(keyword.kwlist) | frozenset(getattr(keyword, "softkwlist", ())) | frozenset(dir(builtins))


def _spell(name: str) -> str:
    """ASCII letters, digits and `_` kept; punctuation spelt out."""
    parts = []
    for ch in name:
        if ch.isascii() and (ch.isalnum() or ch == "_"):
            parts.append(ch)
        elif ch in _SPELLED:
            parts.append(f"_{_SPELLED[ch]}_")
        else:
            parts.append(f"_u{ord(ch):x}_")
    return "".join(parts)


def c_identifier(name: str) -> str:
    """A C identifier spelling of `name` (not yet unique: use a Namer).  No
    leading `_` and no `__` (reserved in C), never a keyword or a type."""
    text = re.sub(r"_+", "_", _spell(name)).strip("_") or "x"
    if text[0].isdigit() or text in C_KEYWORDS:
        text = "x_" + text
    return text


def python_identifier(name: str) -> str:
    """A Python identifier spelling of `name`: never a keyword, builtin or dunder."""
    text = re.sub(r"_+", "_", _spell(name)).strip("_") or "x"
    if text[0].isdigit():
        text = "n_" + text
    if text in PYTHON_RESERVED:
        text += "_"
    return text


#: a file name stays well under the 255 bytes file systems allow, suffixes included
MAX_FILE_STEM = 80


def file_stem(name: str) -> str:
    """A file name stem for a model name: only ASCII letters, digits and `_`,
    so it can hold no `/`, `..`, newline or leading dot and always names a
    file inside the folder it is joined to.  A long name is cut and told
    apart by a hash of the whole name."""
    text = re.sub(r"_+", "_", _spell(name)).strip("_") or "model"
    if len(text) > MAX_FILE_STEM:
        digest = hashlib.sha256(name.encode("utf-8")).hexdigest()[:10]
        text = f"{text[:MAX_FILE_STEM - 11]}_{digest}"
    return text


class Namer:
    """Unique identifiers in one namespace.  `reserved` spellings are never
    handed out; a collision gets `_2`, `_3`, ... in first-come order."""

    def __init__(self, spell=c_identifier, reserved: frozenset[str] | set[str] = frozenset()):
        self.spell = spell
        self.taken: set[str] = set(reserved)
        self.given: dict[str, str] = {}

    def __call__(self, name: str) -> str:
        if name not in self.given:
            base = self.spell(name)
            candidate, n = base, 2
            while candidate in self.taken:
                candidate, n = f"{base}_{n}", n + 1
            self.taken.add(candidate)
            self.given[name] = candidate
        return self.given[name]


# --------------------------------------------------------------------------
# Text inside generated code


def c_string(text: str) -> str:
    """A C99 string literal.  Everything outside printable ASCII is an octal
    escape (three digits, so a following digit cannot extend it); `?` is
    escaped so no trigraph can form."""
    out = []
    for byte in text.encode("utf-8"):
        ch = chr(byte)
        if ch in '"\\?':
            out.append("\\" + ch)
        elif 32 <= byte < 127:
            out.append(ch)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def c_comment(text: str) -> str:
    """Text safe inside `/* ... */`: ASCII, one line, no `*/`, `/*` or `??`."""
    clean = "".join(ch if 32 <= ord(ch) < 127 else "?" for ch in text)
    while "*/" in clean or "/*" in clean or "??" in clean:
        clean = clean.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")
    return clean.rstrip("\\")


def python_string(text: str) -> str:
    """A Python string literal in pure ASCII."""
    return ascii(text)


def python_comment(text: str) -> str:
    """Text safe after `#`: one line, printable ASCII."""
    return "".join(ch if 32 <= ord(ch) < 127 else "?" for ch in text)

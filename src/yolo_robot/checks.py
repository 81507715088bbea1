"""The one toolkit every reader of user input uses: files, parsed data, problems, limits.

A reader (character, scenario, robot config, trace file, model file, session log, web
message) turns *any* input into either a valid object or the project's own error naming the
source and the place — never a Python traceback. The pieces:

* `read_text` / `read_bytes`: a file's content, or a problem (missing, a folder,
  unreadable, larger than the reader's limit, not UTF-8 — with the line of the bad byte).
* `parse_toml` / `parse_json`: text → data, total: syntax errors, numbers with
  more digits than Python reads (4300), nesting deeper than `MAX_DEPTH`, ``NaN`` in
  JSON and lone surrogates all become an `Invalid` saying so.
* `Problems`: collects every problem with its key path (``general.hello.blink[1]
  .seconds``), so a file is fixed in one pass and nothing half-valid is used.
* typed parsers (`number`, `integer`, `boolean`, `text`,
  `one_of`, `member`, `list_of`): each takes any value and returns the typed value or
  raises `Invalid`; a 400-digit integer is "out of range", never an OverflowError.
* `show` / `escape`: values in messages are shortened and their control
  characters escaped, so a name cannot forge output lines or colour a terminal.
"""

from __future__ import annotations

import math
import os
import sys
import unicodedata
import weakref
from collections.abc import Callable, Iterable, Mapping
from enum import StrEnum
from pathlib import Path
from typing import Any, NoReturn, TypeVar

from yolo_robot.errors import InputFileError, Invalid

__all__ = [
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "MAX_MESSAGE_LENGTH",
    "Invalid",
    "Problems",
    "boolean",
    "check_depth",
    "escape",
    "integer",
    "join",
    "list_of",
    "member",
    "name_key",
    "number",
    "one_of",
    "parse_json",
    "parse_toml",
    "read_bytes",
    "read_text",
    "schema_of",
    "show",
    "text",
]

T = TypeVar("T")
E = TypeVar("E", bound=StrEnum)

#: Deepest nesting of arrays/tables/objects any reader accepts (the shipped files use 5).
MAX_DEPTH = 32
#: Largest text file (character, scenario, robot config) read, in bytes.
MAX_FILE_BYTES = 1 * 1024 * 1024
#: Longest value shown in a message before it is cut.
MAX_MESSAGE_LENGTH = 60


# -- showing values in messages --------------------------------------------------------------
def escape(value: str) -> str:
    """``value`` with control characters (ANSI escapes, newlines, NUL…) written as escapes.

    For printing user-given names and descriptions: printed raw, ``"\\x1b[2J"`` clears the
    terminal and a newline can forge an output line.

    Args:
        value: the text to print.
    """
    if value.isprintable():
        return value
    out = []
    for ch in value:
        if ch.isprintable() or ch == " ":
            out.append(ch)
        else:
            out.append(ch.encode("unicode_escape", "backslashreplace").decode("ascii"))
    return "".join(out)


def show(value: Any, limit: int = MAX_MESSAGE_LENGTH) -> str:
    """A short, printable ``repr`` of any value for a message (never raises).

    Args:
        value: any value (a huge number, a deep list, a string with control characters).
        limit: the most characters shown; a longer text is cut with an ellipsis.
    """
    if isinstance(value, int) and not isinstance(value, bool):
        digits = _digits(value)
        if digits > 20:
            return f"a {digits}-digit {'negative ' if value < 0 else ''}number"
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a message must never fail
        text = f"<{type(value).__name__}>"
    text = escape(text)
    if len(text) > limit:
        text = text[: limit - 1] + "…"
    return text


def _digits(value: int) -> int:
    # bit_length bounds the digits without converting (str() refuses > 4300 digits).
    return max(1, int(abs(value).bit_length() * 0.30103) + 1)


# -- key paths and problems ------------------------------------------------------------------
def join(path: str, key: str | int) -> str:
    """``path`` + a key (``a.b``) or an index (``a[2]``); keys are shown escaped."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    k = show(key)[1:-1] if not key.isprintable() or len(key) > MAX_MESSAGE_LENGTH else key
    return f"{path}.{k}" if path else k


class Problems:
    """Every problem found in one input, each with its key path; raise them all at once."""

    def __init__(self) -> None:
        self.items: list[str] = []

    def __bool__(self) -> bool:
        return bool(self.items)

    def __len__(self) -> int:
        return len(self.items)

    def add(self, path: str, message: str) -> None:
        """Note one problem.

        Args:
            path: where in the file, as a key path (``general.hello.blink``); empty at the top.
            message: what is wrong there.
        """
        self.items.append(f"{path}: {message}" if path else message)

    def add_invalid(self, path: str, exc: Invalid) -> None:
        """Note each (place, message) of an `Invalid`, below ``path``.

        Args:
            path: where in the file, as a key path (``general.hello.blink``); empty at the top.
            exc: what a typed parser raised.
        """
        for at, message in exc.items:
            if not at:
                where = path
            elif at.startswith("[") or not path:
                where = path + at
            else:
                where = f"{path}.{at}"
            self.add(where, message)

    def get(
        self,
        table: Mapping[str, Any],
        key: str,
        path: str,
        parse: Callable[[Any], T],
        default: T,
    ) -> T:
        """``parse(table[key])``, or ``default`` when absent or wrong (the problem noted).

        Args:
            table: the table read.
            key: its key to read.
            path: where the table is, as a key path.
            parse: a typed parser (`number`, `one_of`, ...).
            default: the value when the key is absent or wrong.
        """
        if key not in table:
            return default
        return self.value(table[key], join(path, key), parse, default)

    def value(self, value: Any, path: str, parse: Callable[[Any], T], default: T) -> T:
        """``parse(value)``, or ``default`` with the problem noted at ``path``.

        Args:
            value: the value read.
            path: where in the file, as a key path (``general.hello.blink``); empty at the top.
            parse: a typed parser (`number`, `one_of`, ...).
            default: the value when it is wrong.
        """
        try:
            return parse(value)
        except Invalid as exc:
            self.add_invalid(path, exc)
        except (ValueError, TypeError, ArithmeticError) as exc:
            # Domain parsers (Color.parse, Shape.parse…) raise ValueError with a message.
            self.add(path, _clean_message(exc))
        return default

    def check_keys(self, table: Mapping[str, Any], allowed: Iterable[str], path: str) -> None:
        """Note every key of ``table`` that is not ``allowed`` (the message lists them).

        Args:
            table: the table read.
            allowed: the keys it may have.
            path: where the table is, as a key path.
        """
        names = tuple(allowed)
        for key in table:
            if key not in names:
                self.add(join(path, key), f"unknown key (allowed: {', '.join(names)})")

    def require(self, table: Mapping[str, Any], keys: Iterable[str], path: str) -> bool:
        """Note every key of ``keys`` missing from ``table``; whether none is.

        Args:
            table: the table read.
            keys: the keys it must have.
            path: where the table is, as a key path.
        """
        missing = [k for k in keys if k not in table]
        for k in missing:
            self.add(join(path, k), "missing (required)")
        return not missing

    def table(self, value: Any, path: str, what: str = "a table") -> Mapping[str, Any]:
        """``value`` if it is a table, else ``{}`` with the problem noted.

        Args:
            value: the value read.
            path: where in the file, as a key path (``general.hello.blink``); empty at the top.
            what: how the message names what was expected.
        """
        if isinstance(value, Mapping):
            return value
        self.add(path, f"expected {what}, got {show(value)}")
        return {}

    def raise_for(self, error: type[InputFileError], source: str, limit: int = 50) -> None:
        """Raise ``error(source, problems)`` if any (at most ``limit`` listed, then a count).

        Args:
            error: the reader's error class (`CharacterError`, `ScenarioError`, ...).
            source: the file (or label) the problems are in.
            limit: the most problems listed.
        """
        if self.items:
            items = self.items
            if len(items) > limit:
                items = [*items[:limit], f"... and {len(items) - limit} more problems"]
            raise error(source, items)


def _clean_message(exc: BaseException) -> str:
    text = str(exc) or type(exc).__name__
    if "integer string conversion" in text:  # int() refusing a number of > 4300 digits
        return f"a number has more than {sys.get_int_max_str_digits()} digits"
    return escape(text if len(text) <= 300 else text[:299] + "…")


# -- typed parsers: any value in, the typed value or Invalid out -----------------------------
#: parser → the JSON Schema of what it accepts (made when asked: a ``one_of`` may read a
#: live registry), noted by the parser factories below, so a form (the character designer)
#: shows the engine's own ranges and choices without a copy of them.
_SCHEMAS: weakref.WeakKeyDictionary[Callable[[Any], Any], Callable[[], dict[str, Any]]] = (
    weakref.WeakKeyDictionary()
)


def _noted(parse: Callable[[Any], T], schema: Callable[[], dict[str, Any]]) -> Callable[[Any], T]:
    _SCHEMAS[parse] = schema
    return parse


def schema_of(parse: Callable[[Any], Any]) -> dict[str, Any] | None:
    """The JSON Schema of a parser made here (a fresh dict), or None for any other parser."""
    make = _SCHEMAS.get(parse)
    return None if make is None else make()


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _bound(lo: float, hi: float, low_open: bool) -> str:
    if hi == math.inf:
        return f"{'>' if low_open else '≥'} {lo:g}"
    if low_open:
        return f"> {lo:g} and ≤ {hi:g}"
    return f"from {lo:g} to {hi:g}"


_FLOAT_MAX = sys.float_info.max


def number(
    lo: float = -math.inf, hi: float = math.inf, *, low_open: bool = False, what: str = "a number"
) -> Callable[[Any], float]:
    """A finite number in [lo, hi] (or (lo, hi] with ``low_open``) as a float.

    Args:
        lo: the least value accepted.
        hi: the greatest value accepted.
        low_open: refuse ``lo`` itself (a duration > 0).
        what: how a message names the value (``a time limit in seconds``).
    """

    def parse(v: Any) -> float:
        if not _is_number(v):
            raise Invalid(f"must be {what}, got {show(v)}")
        # Compare before converting: float() of a 400-digit integer overflows.
        if isinstance(v, float) and not math.isfinite(v):
            raise Invalid(f"must be a finite number, got {show(v)}")
        inside = (lo < v if low_open else lo <= v) and v <= hi
        if not inside:
            raise Invalid(f"must be {what} {_bound(lo, hi, low_open)}, got {show(v)}")
        if not -_FLOAT_MAX <= v <= _FLOAT_MAX:  # an unbounded range and a 400-digit integer
            raise Invalid(f"must be a finite number, got {show(v)}")
        return float(v)

    schema: dict[str, Any] = {"type": "number"}
    if math.isfinite(lo):
        schema["exclusiveMinimum" if low_open else "minimum"] = lo
    if math.isfinite(hi):
        schema["maximum"] = hi
    return _noted(parse, lambda: dict(schema))


def integer(lo: int, hi: int, *, what: str = "a whole number") -> Callable[[Any], int]:
    """A whole number in [lo, hi] (``true``/``false`` and ``2.0`` are not whole numbers).

    Args:
        lo: the least value accepted.
        hi: the greatest value accepted.
        what: how a message names the value.
    """

    def parse(v: Any) -> int:
        if not isinstance(v, int) or isinstance(v, bool) or not lo <= v <= hi:
            raise Invalid(f"must be {what} from {lo} to {hi}, got {show(v)}")
        return v

    return _noted(parse, lambda: {"type": "integer", "minimum": lo, "maximum": hi})


def boolean(v: Any) -> bool:
    if not isinstance(v, bool):
        raise Invalid(f"must be true or false, got {show(v)}")
    return v


def text(
    max_length: int = 10_000,
    *,
    strip: bool = False,
    non_empty: bool = False,
    one_line: bool = False,
) -> Callable[[Any], str]:
    """A string of at most ``max_length`` characters, valid Unicode (no lone surrogates).

    ``one_line``: a name a page and a terminal show in a line, so no control character
    (a newline, a tab, an escape) and no direction override (U+202E turns the rest of the
    line around it backwards on the page).

    Args:
        max_length: the most characters accepted.
        strip: return it without the white space around it.
        non_empty: refuse an empty (or all white space) text.
        one_line: refuse control characters and direction overrides (a name).
    """

    def parse(v: Any) -> str:
        if not isinstance(v, str):
            raise Invalid(f"must be a string, got {show(v)}")
        if len(v) > max_length:
            raise Invalid(f"must be at most {max_length} characters, got {len(v)}")
        if not _encodable(v):
            raise Invalid("is not valid Unicode (it holds a lone surrogate)")
        if one_line:
            bad = next((c for c in v if _unprintable(c)), None)
            if bad is not None:
                raise Invalid(
                    f"must be one line of plain text: it holds U+{ord(bad):04X} "
                    f"({unicodedata.name(bad, 'a control character').lower()})"
                )
        s = v.strip() if strip else v
        if non_empty and not s.strip():
            raise Invalid("must not be empty")
        return s

    schema: dict[str, Any] = {"type": "string", "maxLength": max_length}
    if non_empty:
        schema["minLength"] = 1
    return _noted(parse, lambda: dict(schema))


#: Direction embeddings, overrides and isolates, and the line and paragraph separators.
_LAYOUT_CHARS = frozenset(
    [*map(chr, range(0x202A, 0x202F)), *map(chr, range(0x2066, 0x206A)), "\u2028", "\u2029"]
)


def _unprintable(c: str) -> bool:
    return c in _LAYOUT_CHARS or unicodedata.category(c) == "Cc"


def _encodable(s: str) -> bool:
    try:
        s.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def name_key(value: str) -> str:
    """The one normalisation of names users type: ``Ease-In`` / ``ease in`` → ``ease_in``."""
    return value.strip().lower().replace("-", "_").replace(" ", "_")


def mapping(what: str = "a table") -> Callable[[Any], dict[str, Any]]:
    """A JSON object / TOML table (its values are checked by whoever reads them)."""

    def parse(v: Any) -> dict[str, Any]:
        if not isinstance(v, dict):
            raise Invalid(f"must be {what} (an object), got {show(v)}")
        return v

    return parse


def one_of(
    choices: Iterable[str],
    *,
    normalise: Callable[[str], str] = name_key,
    explain: Callable[[Any], str] | None = None,
) -> Callable[[Any], str]:
    """One of ``choices`` (looked up through ``normalise``); the message lists them, or is
    ``explain(value)`` (a page word or a near miss told its file name).

    ``choices`` may be a live registry (a dict): kinds registered later are accepted too.

    Args:
        choices: the accepted names (a live registry is read at each call).
        normalise: how a value becomes a name to look up (by default `name_key`: ``Ease-In``
            is ``ease_in``).
        explain: the message for a refused value, instead of the list of choices.
    """

    def parse(v: Any) -> str:
        names = tuple(choices)
        key = normalise(v) if isinstance(v, str) else None
        if key not in names:
            if explain is not None:
                raise Invalid(explain(v))
            raise Invalid(f"{show(v)} is not one of {', '.join(names)}")
        return key

    return _noted(parse, lambda: {"type": "string", "enum": list(choices)})


def member(kind: type[E]) -> Callable[[Any], E]:
    """A member of the enum ``kind`` by its value: `one_of` its values (the same message
    and schema), typed as the enum, so a file's word and Python's member are one value."""
    values = one_of([m.value for m in kind])

    def parse(v: Any) -> E:
        return kind(values(v))

    return _noted(parse, lambda: {"type": "string", "enum": [m.value for m in kind]})


def list_of(
    item: Callable[[Any], T],
    *,
    length: int | None = None,
    min_length: int = 0,
    max_length: int = 1_000_000,
    what: str = "a list",
) -> Callable[[Any], list[T]]:
    """A list whose every element ``item`` accepts; each bad element reported at ``[i]``.

    Args:
        item: the parser of each element.
        length: the exact number of elements, if one is required.
        min_length: the fewest elements.
        max_length: the most elements.
        what: how a message names the list.
    """

    def parse(v: Any) -> list[T]:
        if not isinstance(v, list | tuple):
            raise Invalid(f"must be {what}, got {show(v)}")
        n = len(v)
        if length is not None and n != length:
            raise Invalid(f"must be {what} of {length} values, got {show(v)}")
        if not min_length <= n <= max_length:
            raise Invalid(f"must be {what} of {min_length} to {max_length} values, got {n}")
        out: list[T] = []
        bad: list[tuple[str, str]] = []
        for i, x in enumerate(v):
            try:
                out.append(item(x))
            except Invalid as exc:
                for a, m in exc.items:
                    bad.append((f"[{i}]" + (f".{a}" if a and not a.startswith("[") else a), m))
            except (ValueError, TypeError, ArithmeticError) as exc:
                bad.append((f"[{i}]", _clean_message(exc)))
        if bad:
            raise Invalid(items=bad)
        return out

    return parse


# -- files and text → data --------------------------------------------------------------------
def read_bytes(path: str | os.PathLike[str], max_bytes: int) -> bytes:
    """A file's bytes; `Invalid` saying why not (missing, a folder, too large…)."""
    p = Path(path)
    try:
        with p.open("rb") as f:
            data = f.read(max_bytes + 1)
    except FileNotFoundError:
        raise Invalid("cannot read file: no such file") from None
    except IsADirectoryError:
        raise Invalid("cannot read file: it is a folder") from None
    except PermissionError:
        raise Invalid("cannot read file: permission denied") from None
    except OSError as exc:
        raise Invalid(f"cannot read file: {escape(exc.strerror or str(exc))}") from None
    if len(data) > max_bytes:
        raise Invalid(f"larger than {_size(max_bytes)} (the most this reader accepts)")
    return data


def _size(n: int) -> str:
    for unit, k in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= k:
            return f"{n / k:g} {unit}"
    return f"{n} bytes"


def decode(data: bytes) -> str:
    """UTF-8 text (a BOM is dropped); `Invalid` naming the line of a bad byte."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise Invalid(
            f"not UTF-8 text (byte 0x{data[exc.start]:02x} on line {line}); save it as UTF-8"
        ) from None


def page_text(text: str) -> str:
    """A file's text as a page read it: ``File.text()`` turns bytes that are not UTF-8 into
    U+FFFD, so those are refused as `decode` refuses the bytes themselves.

    Args:
        text: what the page sent.
    """
    at = text.find("\ufffd")
    if at >= 0:
        line = text.count("\n", 0, at) + 1
        raise Invalid(f"not UTF-8 text (a byte that is not text on line {line}); save it as UTF-8")
    return text


def read_text(path: str | os.PathLike[str], max_bytes: int = MAX_FILE_BYTES) -> str:
    """A UTF-8 text file's content; `Invalid` saying why it cannot be read.

    Args:
        path: the file.
        max_bytes: the largest file read (a larger one is refused, not read).
    """
    return decode(read_bytes(path, max_bytes))


def check_depth(data: Any, max_depth: int = MAX_DEPTH) -> None:
    """Raise `Invalid` if ``data`` nests deeper than ``max_depth`` or holds a string
    that is not valid Unicode (a lone surrogate, which JSON's ``\\ud800`` can make)."""
    stack: list[tuple[Any, int]] = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, str):
            if not value.isascii() and not _encodable(value):
                raise Invalid("holds a string that is not valid Unicode (a lone surrogate)")
        elif isinstance(value, Mapping | list | tuple):
            if depth >= max_depth:
                raise Invalid(f"nested more than {max_depth} levels deep")
            if isinstance(value, Mapping):
                for k, v in value.items():
                    stack.append((k, depth + 1))
                    stack.append((v, depth + 1))
            else:
                stack.extend((v, depth + 1) for v in value)


def parse_toml(source_text: str, max_depth: int = MAX_DEPTH) -> dict[str, Any]:
    """TOML text → a table; `Invalid` for anything tomllib or the limits refuse.

    Args:
        source_text: the TOML text.
        max_depth: the deepest nesting of arrays and tables accepted.
    """
    import tomllib  # here, not at the top: ``yolo-robot --help`` imports this module

    try:
        data = tomllib.loads(source_text)
    except tomllib.TOMLDecodeError as exc:
        raise Invalid(f"not valid TOML: {exc}") from None
    except RecursionError:
        raise Invalid(f"not valid TOML: nested more than {max_depth} levels deep") from None
    except ValueError as exc:  # int() refusing more than 4300 digits, and the like
        raise Invalid(f"not valid TOML: {_clean_message(exc)}") from None
    check_depth(data, max_depth)
    return data


def _no_constant(name: str) -> NoReturn:
    raise Invalid(f"{name} is not a finite number (JSON has no {name})")


def _finite_float(literal: str) -> float:
    value = float(literal)
    if not math.isfinite(value):  # 1e400 would silently become inf
        raise Invalid(f"{show(literal)} is too large for a number (the largest is about 1.8e308)")
    return value


def parse_json(source_text: str | bytes, max_depth: int = MAX_DEPTH) -> Any:
    """JSON text → data; `Invalid` for syntax, NaN/Infinity, huge numbers, depth.

    Args:
        source_text: the JSON text (or its UTF-8 bytes).
        max_depth: the deepest nesting of arrays and objects accepted.
    """
    import json

    try:
        data = json.loads(source_text, parse_constant=_no_constant, parse_float=_finite_float)
    except Invalid:
        raise
    except json.JSONDecodeError as exc:
        raise Invalid(f"not JSON ({exc.msg} at character {exc.pos + 1})") from None
    except RecursionError:
        raise Invalid(f"not JSON this reader accepts: nested more than {max_depth} deep") from None
    except UnicodeDecodeError:
        raise Invalid("not UTF-8 text") from None
    except ValueError as exc:  # more than 4300 digits
        raise Invalid(f"not JSON this reader accepts: {_clean_message(exc)}") from None
    check_depth(data, max_depth)
    return data


def load_toml_file(
    path: str | os.PathLike[str],
    error: type[InputFileError],
    source: str | None = None,
    max_bytes: int = MAX_FILE_BYTES,
) -> dict[str, Any]:
    """A TOML file's table, or ``error(source, [why])`` — the one way readers open TOML."""
    name = source if source is not None else str(path)
    try:
        return parse_toml(read_text(path, max_bytes))
    except Invalid as exc:
        raise error(name, [str(exc)]) from None


# -- command-line values ----------------------------------------------------------------------
def cli_number(
    lo: float = -math.inf, hi: float = math.inf, *, low_open: bool = False, what: str = "a number"
) -> Callable[[str], float]:
    """An argparse ``type``: a finite number in range, else a usage error saying the range."""
    check = number(lo, hi, low_open=low_open, what=what)

    def convert(raw: str) -> float:
        import argparse

        try:
            value = float(raw)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {what}, got {show(raw)}") from None
        try:
            return check(value)
        except Invalid as exc:
            # the value as typed, in the "got" part only (never inside the bounds: 0.001)
            said = str(exc).replace(f"got {show(value)}", f"got {raw}")
            raise argparse.ArgumentTypeError(said) from None

    return convert


def cli_integer(lo: int, hi: int, *, what: str = "a whole number") -> Callable[[str], int]:
    """An argparse ``type``: a whole number in range, else a usage error saying the range."""
    check = integer(lo, hi, what=what)

    def convert(raw: str) -> int:
        import argparse

        try:
            value = int(raw) if len(raw) < 40 else None
        except ValueError:
            value = None
        if value is None:
            raise argparse.ArgumentTypeError(f"must be {what} from {lo} to {hi}, got {show(raw)}")
        try:
            return check(value)
        except Invalid as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return convert


# -- the ranges of the numbers users and files give, each declared once -----------------------
#: The control rate (Hz) the session commands and a log's header accept: the loop has no
#: use for more, and below 1 Hz a tick's time step is longer than any behaviour's beat.
MIN_RATE_HZ = 1.0
MAX_RATE_HZ = 1000.0
#: Largest session time accepted anywhere (a log's ``t``, ``max_seconds``): about 115 days.
MAX_SESSION_SECONDS = 1e7
#: Longest story a character may tell (the three phases together), and the longest
#: behaviour part (one repetition's ``seconds``; ``seconds`` × ``repetitions`` likewise):
#: a session is a child's play time, and a file that says days is a typo.
MAX_STORY_SECONDS = 2 * 3600.0
#: How much faster or slower than real time a replay may run.
MIN_REPLAY_SPEED = 0.01
MAX_REPLAY_SPEED = 1000.0
#: Seeds: what a 64-bit integer holds (a log's header and ``--seed`` alike).
MAX_SEED = 2**63 - 1

rate = number(MIN_RATE_HZ, MAX_RATE_HZ, what="a rate in Hz")
seed = integer(-MAX_SEED - 1, MAX_SEED, what="a seed")
session_seconds = number(0, MAX_SESSION_SECONDS, what="a session time in seconds")
time_limit = number(0, MAX_SESSION_SECONDS, low_open=True, what="a time limit in seconds")
replay_speed = number(MIN_REPLAY_SPEED, MAX_REPLAY_SPEED, what="a replay speed")

cli_rate = cli_number(MIN_RATE_HZ, MAX_RATE_HZ, what="a rate in Hz")
cli_seed = cli_integer(-MAX_SEED - 1, MAX_SEED, what="a seed")
cli_video_seconds = cli_number(0, MAX_SESSION_SECONDS, what="a time in the video in seconds")
cli_replay_speed = cli_number(MIN_REPLAY_SPEED, MAX_REPLAY_SPEED, what="a replay speed")


def path_exists(p: Path) -> bool:
    """``p.exists()`` for a name a user typed: a name too long for the file system (or
    otherwise impossible) is a file that is not there, not an ``OSError``."""
    try:
        return p.exists()
    except OSError:
        return False


# -- output paths ------------------------------------------------------------------------------
def _writable_place(p: Path) -> str | None:
    """Why ``p`` (not there yet) cannot be made, if it cannot: its nearest existing
    ancestor must be a folder this process may write in."""
    for d in p.parents:
        if d.exists():
            if not d.is_dir():
                return f"{d} is a file, not a folder"
            if not os.access(d, os.W_OK | os.X_OK):
                return f"cannot write in {d}: permission denied"
            return None
    return None


def _stat_problem(p: Path) -> str | None:
    """Why ``p`` cannot even be looked at (a name too long for the file system), if so."""
    try:
        p.exists()
    except OSError as exc:
        return f"cannot be used: {exc.strerror or exc}"
    return None


def output_file_problem(p: Path) -> str | None:
    """Why a file cannot be written at ``p``, before any work is done (None: it can)."""
    if (why := _stat_problem(p)) is not None:
        return why
    if p.is_dir():
        return "is a folder: give a file name"
    if p.exists():
        if not p.is_file():
            return "is not a regular file (a device, a pipe): give a file name"
        if not os.access(p, os.W_OK):
            return "cannot be written: permission denied"
        return None
    return _writable_place(p)


def output_folder_problem(p: Path) -> str | None:
    """Why files cannot be written into the folder ``p`` (made if missing), if so."""
    if (why := _stat_problem(p)) is not None:
        return why
    if p.exists():
        if not p.is_dir():
            return "is not a folder (a file, a device)"
        if not os.access(p, os.W_OK | os.X_OK):
            return "cannot be written: permission denied"
        return None
    return _writable_place(p)


def _cli_path(problem: Callable[[Path], str | None]) -> Callable[[str], Path]:
    def convert(raw: str) -> Path:
        import argparse

        p = Path(raw)
        why = problem(p)
        if why is not None:
            raise argparse.ArgumentTypeError(f"{escape(raw)}: {why}")
        return p

    return convert


#: argparse ``type``\ s of output paths: a folder where a file goes (or the reverse), a
#: device such as /dev/full, or a place this process cannot write is refused before work.
cli_output_file = _cli_path(output_file_problem)
cli_output_folder = _cli_path(output_folder_problem)

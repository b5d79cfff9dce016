"""Reading the documentation's fenced blocks and comparing shown output with actual output.

The helpers of tests/test_docs.py, kept apart so that their own tests (in the same file) can
exercise them on small made-up texts.

Conventions of the documentation (README.md, docs/*.md, docs/design/*.md):

* A fenced block whose lines start with ``$ `` is a *session*: each ``$ hingeless ...`` line
  (continued by a trailing ``\\``) is a command, and the lines after it up to the next ``$``
  line or the end of the block are its output (stdout and stderr as a terminal shows them).
  A line ``...`` in the output means "lines omitted here".
* Any other fenced block without a language (or ``sh``, ``bash``, ``console``, ``shell``)
  holds *commands* without output, one per logical line; ``#`` starts a comment, and
  ``> FILE`` redirects the standard output to FILE.
* A ``python`` block is run as a script. A top-level expression statement whose line ends in
  ``# -> TEXT`` shows its value: ``str(value)`` must match TEXT as an output line does.
* A ``toml`` block whose first line is a comment ``# NAME.toml`` is the file NAME.toml for the
  other blocks of the same document.

Matching one shown line against one actual line: both are cut into numbers and the text
between them; the text must be equal modulo whitespace, and each number shown must be the
actual number rounded to the digits shown (a shown 0.0046 accepts a printed 0.00456, a shown
0.00456 rejects a printed 0.0046: the document may not show digits the program does not
print).
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass, field
from decimal import ROUND_HALF_EVEN, Decimal
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHELL_LANGUAGES = ("", "sh", "bash", "console", "shell", "text")
OMITTED = ("...", "…")


def documents() -> list[Path]:
    """README.md, docs/*.md and docs/design/*.md, relative to the repository root."""
    paths = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
             *sorted((ROOT / "docs" / "design").glob("*.md"))]
    return [p.relative_to(ROOT) for p in paths]


# ------------------------------------------------------------------------------ blocks


@dataclass(frozen=True)
class Command:
    """One command of a block: its text, the document line it starts on, the output shown."""

    text: str
    line: int
    shown: tuple[str, ...] | None = None  # None: the block shows no output

    def argv(self) -> tuple[list[str], str | None]:
        """The words of the command and the file its stdout is redirected to (or None)."""
        words = shlex.split(self.text, comments=True)
        unsupported = [w for w in words if w in ("|", "&&", ";", "<", ">>", "2>", "2>&1", "&")]
        if unsupported:
            raise ValueError(f"line {self.line}: the harness runs no shell: {unsupported[0]!r}")
        target = None
        if ">" in words:
            at = words.index(">")
            if at + 2 != len(words):
                raise ValueError(f"line {self.line}: '>' must be followed by one file name")
            target = words[at + 1]
            words = words[:at]
        return words, target


@dataclass(frozen=True)
class Block:
    """A fenced block of a document."""

    doc: str            # path relative to the repository root
    line: int           # line of the opening fence (1-based)
    language: str
    lines: tuple[str, ...] = field(repr=False)

    @property
    def first(self) -> str:
        return next((line.strip() for line in self.lines if line.strip()), "")

    @property
    def id(self) -> str:
        return f"{self.doc}:{self.line}"

    @property
    def kind(self) -> str:
        if self.language == "python":
            return "python"
        if self.language == "toml":
            return "toml"
        if self.language in SHELL_LANGUAGES:
            if any(line.startswith("$ ") for line in self.lines):
                return "session"
            return "commands"
        return "other"

    @property
    def source(self) -> str:
        return "\n".join(self.lines) + "\n"

    def named_file(self) -> str | None:
        """NAME.toml when the block's first line is the comment ``# NAME.toml``."""
        match = re.fullmatch(r"#\s*([\w.-]+\.toml)", self.first)
        return match.group(1) if match else None

    def commands(self) -> list[Command]:
        """The commands of a session or commands block, with their shown output."""
        out: list[Command] = []
        session = self.kind == "session"
        index = 0
        lines = self.lines
        while index < len(lines):
            raw = lines[index]
            start = self.line + 1 + index
            if session and not raw.startswith("$ "):
                if raw.strip():
                    raise ValueError(f"{self.doc}:{start}: output before the first '$' line")
                index += 1
                continue
            text = raw[2:] if session else raw
            while text.rstrip().endswith("\\") and index + 1 < len(lines):
                index += 1
                text = text.rstrip()[:-1].rstrip() + " " + lines[index].strip()
            index += 1
            shown = None
            if session:
                output = []
                while index < len(lines) and not lines[index].startswith("$ "):
                    output.append(lines[index])
                    index += 1
                shown = tuple(output)
            if text.strip() and not text.strip().startswith("#"):
                out.append(Command(text.strip(), start, shown))
        return out


def blocks(doc: str | Path) -> list[Block]:
    """Every fenced block of a document (``` or ~~~ fences, not indented more than 3)."""
    doc = str(doc)
    lines = (ROOT / doc).read_text(encoding="utf-8").splitlines()
    found = []
    index = 0
    while index < len(lines):
        match = re.match(r"^ {0,3}(`{3,}|~{3,})\s*([\w+-]*)", lines[index])
        if not match:
            index += 1
            continue
        fence, language = match.group(1), match.group(2).lower()
        end = index + 1
        while end < len(lines) and not lines[end].strip().startswith(fence):
            end += 1
        found.append(Block(doc, index + 1, language, tuple(lines[index + 1:end])))
        index = end + 1
    return found


def prose(doc: str | Path) -> list[tuple[int, str]]:
    """The document's lines outside fenced blocks, numbered from 1."""
    lines = (ROOT / str(doc)).read_text(encoding="utf-8").splitlines()
    inside = None
    out = []
    for number, line in enumerate(lines, start=1):
        match = re.match(r"^ {0,3}(`{3,}|~{3,})", line)
        if inside is None and match:
            inside = match.group(1)
        elif inside is not None and line.strip().startswith(inside):
            inside = None
        elif inside is None:
            out.append((number, line))
    return out


def inline_commands(doc: str | Path) -> list[tuple[int, str]]:
    """The ``hingeless ...`` code spans of a document's prose, with their first line (a span
    may run over a line break within its paragraph)."""
    found = []
    paragraph: list[tuple[int, str]] = []
    for number, line in [*prose(doc), (0, "")]:
        if line.strip():
            paragraph.append((number, line))
            continue
        text = " ".join(part for _, part in paragraph)
        starts = [n for n, part in paragraph for _ in range(len(part) + 1)]
        for match in re.finditer(r"`(hingeless [a-z][^`]*)`", text):
            found.append((starts[min(match.start(), len(starts) - 1)], match.group(1)))
        paragraph = []
    return found


# ------------------------------------------------------------------------------ comparison

NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w])")


def _parts(line: str) -> tuple[list[str], list[str]]:
    pieces = NUMBER.split(line)
    numbers = NUMBER.findall(line)
    texts = [" ".join(piece.split()) for piece in pieces]
    return texts, numbers


def number_matches(shown: str, actual: str) -> bool:
    """Whether the printed ``actual`` rounded to the digits of ``shown`` is ``shown``."""
    want, got = Decimal(shown), Decimal(actual)
    exponent = want.as_tuple().exponent
    if got.as_tuple().exponent > exponent:
        return False  # the document shows digits the program does not print
    return got.quantize(Decimal((0, (1,), exponent)), rounding=ROUND_HALF_EVEN) == want


def line_matches(shown: str, actual: str) -> bool:
    """Whether one actual output line is the line shown (text modulo whitespace, numbers to
    the digits shown)."""
    shown_texts, shown_numbers = _parts(shown)
    actual_texts, actual_numbers = _parts(actual)
    if shown_texts != actual_texts or len(shown_numbers) != len(actual_numbers):
        return False
    return all(number_matches(s, a) for s, a in zip(shown_numbers, actual_numbers))


def mismatch(shown: list[str] | tuple[str, ...], actual: str) -> str | None:
    """None when the actual output reproduces the shown lines, else what differs.

    Blank lines are ignored on both sides; a shown line ``...`` stands for any number of
    actual lines (the lines around it are matched in order).
    """
    got = [line for line in actual.splitlines() if line.strip()]
    want = [line for line in shown if line.strip()]
    segments: list[list[str]] = [[]]
    for line in want:
        if line.strip() in OMITTED:
            segments.append([])
        else:
            segments[-1].append(line)
    open_start = bool(want) and want[0].strip() in OMITTED
    open_end = bool(want) and want[-1].strip() in OMITTED
    position = 0
    for number, segment in enumerate(segments):
        if not segment:
            continue
        first = number == 0 and not open_start
        last = number == len(segments) - 1 and not open_end
        candidates = [position] if first else range(position, len(got) - len(segment) + 1)
        if last:
            candidates = [c for c in candidates if c == len(got) - len(segment)]
        for start in candidates:
            window = got[start:start + len(segment)]
            if len(window) == len(segment) and all(map(line_matches, segment, window)):
                position = start + len(segment)
                break
        else:
            return _explain(segment, got[position:])
    if not open_end and position != len(got) and segments[-1]:
        return _explain([], got[position:])
    if not want and got:
        return _explain([], got)
    return None


def _explain(segment: list[str], rest: list[str]) -> str:
    lines = ["shown lines not found in order in the actual output:"]
    for shown, actual in zip(segment, rest):
        if not line_matches(shown, actual):
            lines += ["first difference:", f"  shown : {shown}", f"  actual: {actual}", ""]
            break
    lines += [f"  shown : {line}" for line in segment] or ["  shown : (end of output)"]
    lines += [f"  actual: {line}" for line in rest[:max(len(segment), 1) + 6]]
    if len(rest) > len(segment) + 7:
        lines.append(f"  ... ({len(rest)} actual lines from here)")
    return "\n".join(lines)


# ------------------------------------------------------------------------------ links

LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
PATH_MENTION = re.compile(
    r"(?<![\w/.-])((?:docs|tests|examples|src|benchmarks|scripts)/[\w./-]*\w)")


def slug(heading: str, seen: dict[str, int]) -> str:
    """GitHub's anchor of a heading (lower case, punctuation dropped, spaces to hyphens,
    repeats numbered -1, -2, ...)."""
    text = re.sub(r"`([^`]*)`", r"\1", heading.strip())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"[^\w\- ]", "", text.lower()).replace(" ", "-")
    count = seen.get(text, 0)
    seen[text] = count + 1
    return text if count == 0 else f"{text}-{count}"


def anchors(doc: Path) -> set[str]:
    """The anchors of a Markdown file's headings."""
    seen: dict[str, int] = {}
    rel = doc.relative_to(ROOT)
    return {slug(match.group(1), seen) for _, line in prose(rel)
            if (match := re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line))}


# ------------------------------------------------------------------------------ JSON forms
#
# The documents show the form of a command's JSON output in a JSON-like shorthand:
# {"key": value, "other", ...} where a key without a value has an undescribed value, [form,
# ...] a list of such elements, {...} a record described elsewhere, and anything else (θ,
# null, "or null", bool, [...]) a value. parse_form reads that into nested dicts and lists:
# Form objects map keys to forms or None (undescribed), a list holds its element's form.

FORM_TOKEN = re.compile(r'"[^"]*"|[{}\[\]:,]|\.\.\.|…|[^\s{}\[\]:,"]+')


@dataclass
class ObjectForm:
    keys: dict  # name -> ObjectForm | ListForm | None


@dataclass
class ListForm:
    element: object  # ObjectForm | ListForm | None


def parse_form(text: str):
    """The form of a JSON-like shorthand (see above), or None for a plain value."""
    tokens = FORM_TOKEN.findall(text)
    form, _ = _form(tokens, 0)
    return form


def _form(tokens, at):
    if at >= len(tokens):
        return None, at
    token = tokens[at]
    if token == "{":
        keys: dict = {}
        at += 1
        while at < len(tokens) and tokens[at] != "}":
            if tokens[at].startswith('"'):
                name = tokens[at][1:-1]
                at += 1
                child = None
                if at < len(tokens) and tokens[at] == ":":
                    child, at = _form(tokens, at + 1)
                keys[name] = child
            else:
                at = _skip(tokens, at)
        return ObjectForm(keys), at + 1
    if token == "[":
        element = None
        at += 1
        while at < len(tokens) and tokens[at] != "]":
            if tokens[at] in (",", "...", "…"):
                at += 1
                continue
            child, at = _form(tokens, at)
            element = element or child
        return ListForm(element), at + 1
    return None, at + 1


def _skip(tokens, at):
    """Past one token that is not a key (a value word, ':' or ','), or a nested value."""
    if tokens[at] in ("{", "["):
        return _form(tokens, at)[1]
    return at + 1


def form_problems(form, value, path, seen, optional=frozenset(), also=frozenset()):
    """Compare printed JSON ``value`` with ``form``: the keys printed but not shown, as
    messages; ``seen`` collects, per path, the keys printed (for the keys shown but never
    printed, checked over several runs by the caller). ``also``: keys of the top level
    printed without being shown here."""
    problems = []
    if value is None or form is None:
        return problems
    if isinstance(form, ObjectForm):
        if not form.keys:
            return problems  # {...}: described elsewhere
        if not isinstance(value, dict):
            return [f"{path or 'top'}: shown as a record, printed {type(value).__name__}"]
        seen.setdefault(path, set()).update(value)
        extra = set(value) - set(form.keys) - (set(also) if not path else set())
        if extra:
            problems.append(f"{path or 'top'}: printed but not shown: {sorted(extra)}")
        for name, child in form.keys.items():
            if name in value:
                problems += form_problems(child, value[name], f"{path}.{name}".lstrip("."),
                                          seen, optional)
    elif isinstance(form, ListForm):
        if not isinstance(value, list):
            return [f"{path}: shown as a list, printed {type(value).__name__}"]
        for item in value:
            problems += form_problems(form.element, item, f"{path}[]", seen, optional)
    return problems


def unseen_keys(form, seen, path="", optional=frozenset()):
    """Keys the form shows that no run printed (or a path no run reached), as messages."""
    problems = []
    if isinstance(form, ObjectForm) and form.keys:
        if path not in seen:
            return [f"{path or 'top'}: no run prints it (add a run that does)"]
        missing = set(form.keys) - seen[path] - set(optional)
        if missing:
            problems.append(f"{path or 'top'}: shown but not printed: {sorted(missing)}")
        for name, child in form.keys.items():
            if name not in optional:
                problems += unseen_keys(child, seen, f"{path}.{name}".lstrip("."), optional)
    elif isinstance(form, ListForm):
        problems += unseen_keys(form.element, seen, f"{path}[]", optional)
    return problems

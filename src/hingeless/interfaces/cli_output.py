"""What the command line prints, and how (the library itself never prints).

Text goes through :func:`_out` (stdout) and :func:`_err` (stderr), spelled in ASCII when
the stream cannot encode it; :func:`_print_json` writes a command's JSON (numpy values
to plain ones, non-finite floats to null, the case's model record and plausibility
warnings added); :func:`_table` and :func:`_header` lay out the text tables;
:func:`_reported_errors` turns a user's error into one line ``hingeless: error: ...`` on
stderr with exit status 2, and an interrupt into 130.

The names with a leading underscore are shared by the command modules
(``hingeless.interfaces.cli_*``) and are not part of the package's API.
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import typer

from hingeless.jsonable import plain_json
from hingeless.errors import ConvergenceError, HingelessError, ParameterError
from hingeless.model.parameters import Case
from hingeless.model.summary import section_summary, section_summary_text
from hingeless.validation import validity_note, validity_problems

__all__ = ["EXIT_USAGE", "EXIT_INTERRUPT", "EXIT_TERMINATED", "StderrLine"]

EXIT_USAGE = 2
EXIT_INTERRUPT = 130
EXIT_TERMINATED = 143
"""Exit status of a command ended by SIGTERM: 128 + 15, what a shell reports of a process
the signal ended; the command stops as after Ctrl-C (130), saying what it kept."""

#: The plausibility warnings of the command's case (set by
#: :func:`hingeless.interfaces.cli_options._case`), for its JSON.
_WARNINGS: list = []

#: Lines for stderr said once the command's options are all checked (:func:`_say_later`).
_PENDING: list = []


def _say_later(text: str) -> None:
    """Say ``text`` on stderr before the command's next line (or when it ends), so that an
    option found bad after it (the case's warnings come before the other options' checks)
    is its error alone; a solve that fails (ConvergenceError) says it before its error."""
    _PENDING.append(text)


def _say_pending() -> None:
    lines = list(_PENDING)
    _PENDING.clear()
    for line in lines:
        typer.echo(_printable(line, sys.stderr), err=True)


class StderrLine:
    """A status line redrawn in place on stderr (progress of long work); ``close`` ends it."""

    drawn = False

    def _draw(self, text: str, width: int) -> None:
        _say_pending()
        sys.stderr.write("\r" + text.ljust(width))
        sys.stderr.flush()
        self.drawn = True

    def close(self) -> None:
        """End the line, if one was drawn."""
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self.drawn = False


@contextlib.contextmanager
def _reported_errors() -> Iterator[None]:
    """Turn a user's error into one stderr line and exit status 2; an interrupt into 130."""
    _WARNINGS.clear()  # a new command: no warnings yet
    _PENDING.clear()
    try:
        yield
    except HingelessError as exc:
        if not isinstance(exc, ConvergenceError):  # a bad option: its error alone
            _PENDING.clear()
        message = " ".join(str(exc).split()) or type(exc).__name__
        _err(f"hingeless: error: {message}")
        raise typer.Exit(EXIT_USAGE) from None
    except KeyboardInterrupt:
        _say_pending()
        raise typer.Exit(EXIT_INTERRUPT) from None
    _say_pending()  # a command that printed nothing


def _distinct(outputs) -> None:
    """Refuse two outputs that name one file (:meth:`pathlib.Path.resolve`: ``r.nc`` and
    ``./r.nc``), which would overwrite each other: one line naming the option(s).

    Parameters
    ----------
    outputs : sequence of (path, option)
        The output paths as typed and the option of each (one option may come several
        times: a repeatable ``--output``).
    """
    seen: dict = {}
    for path, option in outputs:
        key = Path(path).resolve()
        if key in seen:
            first, other = seen[key]
            if option == other:
                raise ParameterError(f"{option} names the same file twice ({str(first)!r} and "
                                     f"{str(path)!r}); give each {option} its own file")
            raise ParameterError(f"{option} and {other} name the same file {str(path)!r}; "
                                 "give each its own")
        seen[key] = (path, option)


def _err(text: str) -> None:
    _say_pending()
    typer.echo(_printable(text, sys.stderr), err=True)


def _out(text: str = "") -> None:
    _say_pending()
    typer.echo(_printable(text, sys.stdout))


_ASCII = str.maketrans({
    "Λ": "L", "κ": "kappa", "β": "beta", "γ": "gamma", "θ": "theta", "φ": "phi",
    "ω": "w", "≥": ">=", "≤": "<=", "…": "...", "—": "-", "−": "-",
    "–": "-", "·": " ", "²": "^2", "⁴": "^4", "Ω": "Omega",
})


def _printable(text: str, stream: Any) -> str:
    """``text``, spelled in ASCII if ``stream`` cannot encode it."""
    encoding = getattr(stream, "encoding", None) or "ascii"
    try:
        text.encode(encoding)
    except (UnicodeEncodeError, LookupError):
        ascii_text = text.replace("R̄", "Rbar").translate(_ASCII)
        return ascii_text.encode("ascii", "replace").decode("ascii")
    return text


def _progress(note: str, json_output: bool) -> None:
    """A short progress note on stderr, only for a person at a terminal."""
    if json_output:
        return
    try:
        interactive = sys.stderr.isatty()
    except (AttributeError, ValueError):
        interactive = False
    if interactive:
        _err(f"hingeless: {note}")


def _print_json(data: Any, case: Case | None = None) -> None:
    """Print ``data`` as JSON; with ``case``, add the model choices in force as ``"model"``
    (and, when it chose its number of modes, ``"mode_convergence"``); with plausibility
    warnings about the command's case, add them as ``"warnings"``."""
    if case is not None:
        data = {**data, "model": _model_record(case)}
    convergence = None if case is None else case.mode_convergence
    if convergence is not None and isinstance(data, dict):  # modes = "auto": N and its error
        data = {**data, "mode_convergence": convergence.to_dict()}
    if _WARNINGS and isinstance(data, dict):
        data = {**data, "warnings": list(_WARNINGS)}
    _say_pending()
    typer.echo(json.dumps(plain_json(data), indent=2, allow_nan=False))


def _model_record(case: Case) -> dict:
    """The case name and the modelling choices that decide its numbers (JSON ``"model"``)."""
    o = case.options
    record = {"case": case.name, "model": o.model, "modes": o.modes, "aero": o.aero,
              "coupling": case.blade.coupling, "coupling_model": o.resolved_coupling_model,
              "torsion": o.torsion, "inflow": o.inflow,
              "inflow_dynamics": o.inflow_dynamics}
    if o.rotary_inertia:  # the bending rotary inertia (docs/theory.md §6.1)
        record["rotary_inertia"] = True
    if o.basis != "cantilever":  # the blade's own modes (docs/theory.md §16.11)
        record["basis"] = o.basis
    damping = {d: getattr(case.blade, f"damping_{d}") for d in ("lag", "flap", "torsion")}
    if any(value > 0.0 for value in damping.values()):
        record["structural_damping"] = damping
    if case.rotor is not None:
        record["reference"] = case.rotor.to_dict()
    sections = section_summary(case.blade, case.rotor)
    if sections is not None:  # a uniform blade clamped at the axis gains nothing
        record["sections"] = sections
    return record


def _fixed(value: float, digits: int) -> str:
    """Fixed-point text without a negative zero."""
    return f"{round(float(value), digits) + 0.0:.{digits}f}"


def _g(value: float) -> str:
    return f"{float(value) + 0.0:g}"


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], align: str,
           indent: str = "") -> list:
    """Lines of a plain-text table; ``align`` has one ``l`` or ``r`` per column."""
    headers = [_printable(h, sys.stdout) for h in headers]
    widths = [len(h) for h in headers]
    for row in rows:
        widths = [max(w, len(cell)) for w, cell in zip(widths, row)]

    def line(cells):
        text = [c.ljust(w) if a == "l" else c.rjust(w)
                for c, w, a in zip(cells, widths, align)]
        return (indent + "  ".join(text)).rstrip()

    rule = ["-" * w if h else "" for h, w in zip(headers, widths)]
    return [line(headers), line(rule)] + [line(r) for r in rows]


def _header(case: Case) -> str:
    """One line: the case name and its key parameters."""
    b, o = case.blade, case.options
    parts = [
        f"Λ1={_g(b.lambda_flap)}", f"Λ2={_g(b.lambda_lag)}", f"κ={_g(b.kappa)}",
        f"β_pc={_g(b.precone)}", f"R̄={_g(b.coupling)}", f"γ={_g(b.lock_number)}",
        f"N={o.modes}", f"aero={o.aero}", f"model={o.model}",
        f"coupling_model={o.resolved_coupling_model}",
    ]
    if o.torsion != "elastic":
        parts.append(f"torsion={o.torsion}")
    if o.inflow != "momentum":
        parts.append(f"inflow={o.inflow}")
    if o.inflow_dynamics != "frozen":
        parts.append(f"inflow_dynamics={o.inflow_dynamics}")
    if o.rotary_inertia:
        parts.append("rotary_inertia=true")
    if o.basis != "cantilever":
        parts.append(f"basis={o.basis}")
    if o.model == "rigid":
        for key, value in (("ω_β", b.flap_frequency), ("ω_ζ", b.lag_frequency)):
            if value is not None:
                parts.append(f"{key}={_g(value)}")
    for direction in ("lag", "flap", "torsion"):  # structural damping ratios, when set
        value = getattr(b, f"damping_{direction}")
        if value > 0.0:
            parts.append(f"ζ_{direction}={_g(value)}")
    if b.lock_number == 0.0:
        parts.append("(in vacuo)")
    line = f"case {case.name}: " + "  ".join(parts)
    if case.at_rest:
        r = case.rotor
        line += (f"\nreference: R={_g(r.radius)} m  at rest (rpm 0); units of time 1/Ω_u, "
                 f"Ω_u=√(EI_flap/(m R⁴))={_g(r.rotor_speed)} rad/s  m={_g(r.mass)} kg/m  "
                 f"mΩ_u²R⁴={_g(r.reference_stiffness)} N m²  blades={r.blades}")
    elif case.rotor is not None:
        r = case.rotor
        line += (f"\nreference: R={_g(r.radius)} m  Ω={_g(r.rotor_speed)} rad/s "
                 f"({_g(r.rpm)} rpm, 1/rev = {_g(r.rotor_speed / (2 * math.pi))} Hz)  "
                 f"m={_g(r.mass)} kg/m  mΩ²R⁴={_g(r.reference_stiffness)} N m²  "
                 f"ρ={_g(r.air_density)} kg/m³  blades={r.blades}")
    sections = section_summary_text(section_summary(b, case.rotor))
    if sections is not None:
        line += "\n" + sections
    if case.mode_convergence is not None:
        line += "\n" + case.mode_convergence.text()
    return line


def _theta_deg(theta: float) -> str:
    return f"θ = {_g(round(theta, 10))} rad ({math.degrees(theta):.2f} deg)"


def _validity(thetas: Sequence[float], states) -> list[bool]:
    """Flags of the equilibria outside the model's range of validity; one warning line on
    stderr if there are any (also with --json: stdout stays the JSON)."""
    note = validity_note(thetas, states)
    if note is not None:
        _err(f"hingeless: warning: {note}")
    return [bool(validity_problems(s.tip_flap, s.tip_lag, s.tip_twist)) for s in states]

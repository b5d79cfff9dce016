"""Building the report: its tasks on the studies' executor, then its sections drawn,
then the Markdown and ``numbers.json`` written."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

from ...errors import ParameterError
from ...model.parameters import AERODYNAMIC_MODELS
from ...validation import capped_workers
from .. import execution
from .settings import REPORT_AERO, Report, ReportSettings
from ...jsonable import plain_json
from .text import markdown_document, section_limits
from .tasks import TASK_COST, report_tasks
from .figures import (
    Figures, section_fig2, section_verification, section_vibration_fig3,
    section_vibration_fig4,
)
from .conclusions import (
    section_conclusion1, section_conclusion2, section_conclusion3,
    section_conclusion4, section_conclusion5, section_conclusion6,
)
from .comparisons import section_inflow, section_models, section_torsion


REPORT_WORKERS = 4
"""The most worker processes :func:`build_report` takes unasked (the cap it has had since
it was written; no measurement above 2 cores says more would help or hurt): a library call
starts these processes by default, so what it takes unasked stays bounded; ``workers=N``
(``--workers N``) takes more."""


def build_report(directory="report", *, quick: bool = False,
                 aero: Sequence[str] | None = None, formats: Sequence[str] = ("png", "svg"),
                 workers: int | None = None, progress: Callable | None = None,
                 settings: ReportSettings | None = None) -> Report:
    """Compute the seed's study and write the report folder.

    Parameters
    ----------
    directory : path
        Output folder (created; existing files of the same names are replaced).
    quick : bool
        The CI preset (:meth:`ReportSettings.quick_preset`).
    aero : sequence of {'greenberg', 'quasi-steady'}, optional
        Aerodynamic models; default both.
    formats : sequence of str
        Figure formats, e.g. ``("png", "svg")``.
    workers : int, optional
        Worker processes; default one per CPU this process may run on, at most
        :data:`REPORT_WORKERS` (:func:`hingeless.studies.execution.default_workers`). 1 runs
        in this process.
    progress : callable, optional
        Called as ``progress(done, total, message)`` after each task and figure.
    settings : ReportSettings, optional
        Overrides ``quick``, ``aero`` and ``formats``.

    Returns
    -------
    Report
    """
    started = time.perf_counter()
    if settings is None:
        models = tuple(aero) if aero else REPORT_AERO
        for model in models:
            if model not in AERODYNAMIC_MODELS:
                allowed = ", ".join(repr(m) for m in AERODYNAMIC_MODELS)
                raise ParameterError(f"aero must be one of {allowed}, got {model!r}")
        for extension in formats:
            if extension not in ("png", "svg", "pdf"):
                raise ParameterError(f"figure format must be one of 'png', 'svg', 'pdf', "
                                     f"got {extension!r}")
        preset = ReportSettings.quick_preset if quick else ReportSettings.full
        settings = preset(aero=tuple(dict.fromkeys(models)), formats=tuple(formats))
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise ParameterError(f"cannot write the report into {directory}: it exists and is "
                             "not a folder")
    directory.mkdir(parents=True, exist_ok=True)

    tasks = report_tasks(settings)
    renders = _SECTIONS if len(settings.aero) > 1 else _SECTIONS[:-1]
    total = len(tasks) + len(renders)
    workers = (execution.default_workers(len(tasks), most=REPORT_WORKERS) if workers is None
               else capped_workers(workers, len(tasks)))  # never more processes than tasks
    if workers > 1:
        # Import the drawing modules before the workers fork, so that each need not.
        import matplotlib.backends.backend_agg  # noqa: F401
        import matplotlib.backends.backend_svg  # noqa: F401
        import matplotlib.figure  # noqa: F401
    pool = execution.process_pool(workers) if workers > 1 else None
    executor = execution.SerialExecutor() if pool is None else pool
    window = 1 if pool is None else None  # in this process: the progress after each task
    with execution.pool_lifetime(pool):  # Ctrl-C or an error: stopped, not waited for
        results = _run(tasks, executor, progress, total=total, window=window)
        jobs = {}
        for index, section in enumerate(renders):
            subset = {k: v for k, v in results.items()
                      if k[:2] in section.reads or k[:1] in section.reads}
            jobs[index] = (_render, (section, settings, subset, str(directory)),
                           f"drew {section.note}")
        drawn = _run(jobs, executor, progress, offset=len(tasks), total=total, window=window)
    numbers: dict[str, Any] = {}
    limits, limit_numbers = section_limits(settings, results)
    numbers.update(limit_numbers)
    sections, files = [limits], []
    for index in range(len(renders)):
        lines, part, written = drawn[index]
        sections.append(lines)
        numbers.update(part)
        files.extend(Path(f) for f in written)
    elapsed = time.perf_counter() - started
    numbers["runtime_seconds"] = elapsed
    numbers["workers"] = workers
    text = markdown_document(settings, sections, elapsed, workers)
    markdown = directory / "report.md"
    markdown.write_text(text, encoding="utf-8")
    numbers_file = directory / "numbers.json"
    numbers_file.write_text(json.dumps(plain_json(numbers), indent=2, allow_nan=False),
                            encoding="utf-8")
    return Report(directory=directory, markdown=markdown, numbers_file=numbers_file,
                  figures=tuple(files), numbers=numbers, elapsed=elapsed,
                  settings=settings)


def _run(tasks: dict, executor, progress: Callable | None, offset: int = 0,
         total: int | None = None, window: int | None = None) -> dict:
    """Run ``{key: (function, args, note)}`` on ``executor``, the expensive first, at most
    ``window`` at a time (default all)."""
    order = sorted(tasks, key=lambda k: -TASK_COST.get(tasks[k][0], 1.0))
    total = len(order) if total is None else total
    results: dict = {}

    def on_result(key, value):
        results[key] = value
        if progress is not None:
            progress(offset + len(results), total, tasks[key][2])

    execution.run_tasks(executor, [(key, *tasks[key][:2]) for key in order], on_result,
                        window)
    return results


@dataclass(frozen=True)
class Section:
    """One section of the report.

    Attributes
    ----------
    draw : callable
        ``draw(settings, results, figures, numbers) -> list of str``: draws the section's
        figures, records its numbers, returns its Markdown lines.
    reads : frozenset of tuple
        The result keys it reads, by their first one or two parts.
    note : str
        What it is, for the progress callback.
    """

    draw: Callable
    reads: frozenset
    note: str


def _render(section: Section, settings: ReportSettings, results: dict, directory: str):
    """Draw and save one section's figures; return (Markdown lines, numbers, files)."""
    figures = Figures(Path(directory), settings.formats)
    numbers: dict = {}
    lines = section.draw(settings, results, figures, numbers)
    return lines, numbers, [str(f) for f in figures.files]


#: The sections in the order of the document; the comparison of the models comes last (and
#: only with two models or more).
_SECTIONS = [
    Section(section_fig2, frozenset({("sweep", "fig3")}), "Fig. 2"),
    Section(section_vibration_fig3, frozenset({("simulate", "fig3"), ("sweep", "fig3")}),
            "Fig. 3"),
    Section(section_vibration_fig4, frozenset({("simulate", "fig4"), ("sweep", "fig4")}),
            "Fig. 4"),
    Section(section_verification, frozenset({("critical", "eq15")}), "the verification"),
    Section(section_conclusion4, frozenset({("sweep", "eq15"), ("sweep", "nodrag"),
                                             ("sweep", "fig3"), ("sweep", "fig4"),
                                             ("sweep", "noprecone")}), "conclusion 4"),
    Section(section_conclusion5, frozenset({("sweep", "eq15"), ("critical", "eq15")}),
            "conclusion 5"),
    Section(section_torsion, frozenset({("sweep", "torsion")}),
            "the torsional-flexibility claim"),
    Section(section_conclusion1, frozenset({("frequency",), ("critical", "kappa")}),
            "conclusion 1"),
    Section(section_conclusion2, frozenset({("critical", "modes")}), "conclusion 2"),
    Section(section_conclusion3, frozenset({("critical", "precone"),
                                             ("equilibria", "precone")}), "conclusion 3"),
    Section(section_conclusion6, frozenset({("critical", "drag")}), "conclusion 6"),
    Section(section_inflow, frozenset({("critical", "inflow"), ("critical", "eq15"),
                                        ("inflow",)}), "the inflow options"),
    Section(section_models, frozenset({("sweep", "fig3"), ("sweep", "eq15"),
                                        ("critical", "eq15"), ("simulate",)}),
            "Greenberg against quasi-steady"),
]

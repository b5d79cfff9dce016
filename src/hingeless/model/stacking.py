"""Stacking the equations of many operating points into one batch, by declaration.

The constants of :class:`hingeless.model.equations.BladeEquations` live in one frozen
dataclass (:class:`hingeless.model.constants.BladeConstants`, with the section-load
constants :class:`hingeless.model.aerodynamics.SectionCoefficients` nested in it) whose
every field says, in its metadata, how it stacks across the P operating points of a lockstep
batch (:func:`stacks`):

``"per_point"``
    Each point's value, stacked along a new first axis: a scalar becomes a (P, 1) column
    and a node array (G,) a (P, G) row block, both broadcasting against the (P, G) fields
    of the residual and the (P, D, G) derivative blocks of its jets
    (:mod:`hingeless.model.jets`); an (n,) or (n, n) array becomes (P, n) or (P, n, n); a
    tuple of arrays stacks element by element.
``"per_point_vector"``
    Each point's scalar, as a (P,) vector (the inflow row's and the thrust's constants).
``"shared"``
    The same at every point (checked: a difference is refused); the stack keeps it.
``"own"``
    The point's own record (its blade, options, section properties, the in-vacuo modes
    that set its damping), which the stacked residual never reads; the stack keeps the
    first point's.
``"by_fields"``
    A nested frozen dataclass whose own fields declare how they stack.

:func:`stack_equations` and :func:`select_points` are derived from these declarations
(:func:`dataclasses.fields`), so a new constant of the residual is stacked by declaring it,
with no edit here. Everything else an equations object holds (the mode basis, its sizes and
tables, the model's flags) is its structure: :func:`structure_key` says which equations may
stack, and every such attribute must be equal at the points of one stack (checked).
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import weakref

import numpy as np

__all__ = ["PER_POINT", "PER_POINT_VECTOR", "SHARED", "OWN", "BY_FIELDS", "stacks",
           "stack_rule", "structure_key", "stack_equations", "select_points",
           "compact_constants"]

PER_POINT = "per_point"
"""Stacked along a new first axis; scalars as (P, 1) columns."""
PER_POINT_VECTOR = "per_point_vector"
"""Scalars stacked as a (P,) vector."""
SHARED = "shared"
"""Equal at every point (checked); kept."""
OWN = "own"
"""The point's own record, not read by the stacked residual; the first point's is kept."""
BY_FIELDS = "by_fields"
"""A nested dataclass, stacked by its own fields' declarations."""
_RULES = (PER_POINT, PER_POINT_VECTOR, SHARED, OWN, BY_FIELDS)


def stacks(rule: str, **kwargs):
    """A :func:`dataclasses.field` that declares its stacking ``rule`` (one of
    :data:`PER_POINT`, :data:`PER_POINT_VECTOR`, :data:`SHARED`, :data:`OWN`,
    :data:`BY_FIELDS`); other keyword arguments go to :func:`dataclasses.field`."""
    if rule not in _RULES:
        raise ValueError(f"internal: unknown stacking rule {rule!r}, not one of {_RULES}")
    return dataclasses.field(metadata={"stack": rule}, **kwargs)


def stack_rule(field: dataclasses.Field) -> str:
    """The stacking rule a dataclass field declares (an undeclared field is refused)."""
    try:
        return field.metadata["stack"]
    except KeyError:
        raise ValueError(f"internal: the field {field.name!r} declares no stacking rule "
                         "(hingeless.model.stacking.stacks)") from None


@functools.lru_cache(maxsize=None)
def _plan(cls) -> tuple:
    """(name, rule) of each field of the constants class ``cls``, in declaration order
    (:func:`dataclasses.fields` and :func:`stack_rule`, read once per class)."""
    return tuple((field.name, stack_rule(field)) for field in dataclasses.fields(cls))


def _replaced(constants, changes: dict):
    """:func:`dataclasses.replace` of a frozen constants dataclass without a
    ``__post_init__`` (the constants classes have none): the same fields, ``changes``
    taking the place of theirs, without the generated ``__init__``'s per-field work."""
    if not changes:
        return constants
    if not hasattr(constants, "__dict__") or hasattr(constants, "__post_init__"):
        return dataclasses.replace(constants, **changes)  # slots or a check: the general way
    out = object.__new__(type(constants))
    out.__dict__.update(constants.__dict__)
    out.__dict__.update(changes)
    return out


def _same(a, b) -> bool:
    if a is b:
        return True
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.shape(a) == np.shape(b) and bool(np.array_equal(a, b))
    try:
        return bool(a == b)
    except (TypeError, ValueError):
        return False


def _stack_values(values, rule):
    """The values of one field at the P points, stacked by ``rule``."""
    first = values[0]
    if rule == PER_POINT_VECTOR:
        return np.array([float(v) for v in values])
    if isinstance(first, tuple):  # a pair of node arrays: each stacked
        return tuple(np.stack(parts) for parts in zip(*values))
    out = np.array([np.asarray(v, dtype=float) for v in values])
    return out[:, None] if out.ndim == 1 else out


def _stack_constants(objects, where=""):
    """One dataclass of the P points' ``objects``, each field stacked by its rule."""
    first = objects[0]
    changes = {}
    for field in dataclasses.fields(first):
        rule = stack_rule(field)
        values = [getattr(o, field.name) for o in objects]
        name = where + field.name
        if rule == OWN:
            continue
        if rule == SHARED:
            if not all(_same(values[0], v) for v in values[1:]):
                raise ValueError(f"internal: the shared constant {name!r} differs between "
                                 "the points of one stack (hingeless.model.stacking)")
            continue
        if any((v is None) != (values[0] is None) for v in values):
            raise ValueError(f"internal: the constant {name!r} is set at some points of one "
                             "stack only (their structure_key should differ)")
        if values[0] is None:
            continue
        if rule == BY_FIELDS:
            changes[field.name] = _stack_constants(values, name + ".")
        else:
            changes[field.name] = _stack_values(values, rule)
    return dataclasses.replace(first, **changes)


@functools.lru_cache(maxsize=None)
def _selected_plan(cls) -> tuple:
    """(name, nested) of each field of ``cls`` that a selection of points indexes (the
    per-point ones; ``nested``: a dataclass of its own, :data:`BY_FIELDS`)."""
    return tuple((name, rule == BY_FIELDS) for name, rule in _plan(cls)
                 if rule not in (OWN, SHARED))


def _select_constants(constants, index, compact=False):
    """The stacked ``constants`` of the points ``index`` only (``compact``: constants of
    :func:`compact_constants`, whose one-row arrays, equal at every point, stay as they
    are)."""
    changes = {}
    fields = getattr(constants, "__dict__", None)
    for name, nested in _selected_plan(type(constants)):
        value = getattr(constants, name) if fields is None else fields[name]
        if value is None:
            continue
        if nested:
            changes[name] = _select_constants(value, index, compact)
        elif type(value) is tuple:
            changes[name] = tuple(part[index] for part in value)
        elif not (compact and value.shape[0] == 1):
            changes[name] = value[index]
    return _replaced(constants, changes)


def _optional_constants(constants) -> tuple:
    """Which constants are set (not None), nested ones included: a blade's optional terms."""
    out = []
    for name, rule in _plan(type(constants)):
        value = getattr(constants, name)
        out.append(value is not None)
        if value is not None and rule == BY_FIELDS:
            out.extend(_optional_constants(value))
    return tuple(out)


_KEYS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""equations -> (their constants, basis and options when keyed, their structure_key)."""


def structure_key(equations) -> tuple:
    """What must agree for equations to stack: everything but the constants that
    :func:`stack_equations` stacks.

    The mode basis must be the same object (a root cutout, other quadrature nodes or another
    node set make another basis: its nodes, weights and integration matrices are not
    stacked), and the blades of one stack must be of one kind: all uniform or all with a
    section table, with the same optional terms on (centre-of-mass and aerodynamic-centre
    offsets, pretwist, structural damping: which constants are set), so that every stacked
    constant has one layout. The inflow perturbation (``options.inflow_dynamics``) must be
    the same too: it decides the linearization (with the thrust or not) and the state matrix
    (2n or 2n + 1 states).

    The key is kept for each equations object while its constants, basis and sizes are the
    same objects (a θ_crit map asks for it at every request of every round).
    """
    constants = equations.constants
    try:
        hit = _KEYS.get(equations)
    except TypeError:  # not weakly referable: no cache
        hit = None
    if (hit is not None and hit[0] is constants and hit[1] is equations.basis
            and hit[2] == (equations.rigid, equations.size, equations.nb, equations.nt)):
        return hit[3]
    key = _structure_key(equations, constants)
    try:
        _KEYS[equations] = (constants, equations.basis,
                            (equations.rigid, equations.size, equations.nb, equations.nt), key)
    except TypeError:
        pass
    return key


def _structure_key(equations, constants) -> tuple:
    """:func:`structure_key`, computed."""
    return (equations.rigid, equations.size, equations.nb, equations.nt,
            equations.options.modes, equations.options.torsion, constants.aero.chordwise,
            constants.aero.apparent_mass, constants.axes, constants.has_aero,
            id(equations.basis), equations.sectioned, _optional_constants(constants),
            equations.options.inflow_dynamics)


def _check_structure(equations) -> None:
    """Every attribute of the equations but their constants is their structure, and must be
    equal at every point: the stack keeps the first point's (an attribute that varies from
    point to point outside the declared constants would otherwise take the first point's
    values for all, silently)."""
    first = vars(equations[0])
    for eqs in equations[1:]:
        other = vars(eqs)
        if other.keys() != first.keys():
            raise ValueError("internal: equations of one structure with other attributes: "
                             f"{sorted(other.keys() ^ first.keys())}")
        for name, value in first.items():
            if name != "constants" and not _same(value, other[name]):
                raise ValueError(f"internal: {name!r} differs between points of one "
                                 "structure and is not a declared constant "
                                 "(hingeless.model.stacking)")


def stack_equations(equations):
    """One BladeEquations for P points of one structure, constants stacked as declared.

    Parameters
    ----------
    equations : sequence of BladeEquations
        Equations with equal :func:`structure_key`.

    Returns
    -------
    BladeEquations
        Its residual and linearization take a batch of exactly P rows, row p the point p:
        per-point scalars are (P, 1) columns, per-point node arrays (a section table's mass,
        compliances, inertias, chord-scaled load constants, pretwist, offsets, tension) are
        (P, G), the inflow row's constants (P,) vectors, the structural mass and damping
        (P, n) or (P, n, n) (each constant as its field declares, :func:`stacks`).

    Raises
    ------
    ValueError
        Equations of different structures, a shared constant or a structural attribute that
        differs between the points (internal errors).
    """
    first = equations[0]
    key = structure_key(first)
    if any(structure_key(e) != key for e in equations[1:]):
        raise ValueError("internal: only equations of one structure stack")
    _check_structure(equations)
    out = copy.copy(first)
    out.constants = _stack_constants([e.constants for e in equations])
    return out


def select_points(stacked, index):
    """The stacked equations of the points ``index`` (an index array into the P points)
    only."""
    out = copy.copy(stacked)
    out.constants = _select_constants(stacked.constants, index)
    compact = compact_constants(stacked.constants)
    if compact is not stacked.constants:  # the subset's compact form, from the stack's
        _remember_compact(out.constants, _select_constants(compact, index, compact=True))
    return out


def _compacted(constants):
    """The constants with every per-point array of two dimensions whose P rows are all equal
    replaced by its first row (None: no change anywhere, or constants that do not declare
    how they stack, which no stack holds)."""
    try:
        plan = _plan(type(constants))
    except ValueError:
        return None
    changes = {}
    for name, rule in plan:
        value = getattr(constants, name)
        if value is None:
            continue
        if rule == BY_FIELDS:
            inner = _compacted(value)
            if inner is not None:
                changes[name] = inner
        elif (rule == PER_POINT and isinstance(value, np.ndarray) and value.ndim == 2
              and value.shape[0] > 1 and _rows_identical(value)):
            changes[name] = value[:1]
    return _replaced(constants, changes) if changes else None


def _rows_identical(array) -> bool:
    """Every row of ``array`` is the first, bit for bit (a −0.0 is not a 0.0)."""
    raw = np.ascontiguousarray(array)
    raw = raw.view(np.uint8).reshape(raw.shape[0], -1)
    return bool(np.all(raw == raw[:1]))


_COMPACT: dict = {}
"""id(constants) -> (a weak reference to the constants, their compact form); an entry
leaves with its constants."""


def compact_constants(constants):
    """The constants as the residual reads them: a stack's per-point columns and node rows
    that are equal at every point ((P, 1) or (P, G), e.g. the precone, the coupling, the
    aerodynamic constants of a sweep over the lag stiffness) as their first row ((1, 1),
    (1, G)); the constants themselves when nothing is (one blade, or all differ).

    Broadcasting makes the residual's numbers the same, bit for bit (each element is the
    same operation on the same values), but a constant times a field straight from the
    mode tables (whose derivative blocks are (1, D, G)) keeps one row instead of P, so the
    jet pass (:mod:`hingeless.model.jets`) does less arithmetic. Kept for each constants
    object while it lives (an equations object's constants are replaced, never changed in
    place); a subset's (:func:`select_points`) is taken from its stack's.
    """
    hit = _COMPACT.get(id(constants))
    if hit is not None and hit[0]() is constants:
        return hit[1]
    compact = _compacted(constants)
    return _remember_compact(constants, constants if compact is None else compact)


def _remember_compact(constants, compact):
    """Keep ``compact`` as the compact form of ``constants`` while they live; returns it."""
    key = id(constants)

    def forget(_, key=key):
        _COMPACT.pop(key, None)

    try:
        _COMPACT[key] = (weakref.ref(constants, forget), compact)
    except TypeError:  # not weakly referable: not kept
        pass
    return compact

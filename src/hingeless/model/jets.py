"""Forward-mode derivative-carrying numbers ("jets") for the residual.

A :class:`Jet` is a field at the quadrature nodes together with its exact first derivatives
in a few named directions. The residual of :class:`hingeless.model.equations.BladeEquations` is
written once, with ordinary arithmetic and the small helpers of this module
(:func:`sin_cos`, :func:`integrals`, :func:`zeros_like`); evaluated on plain arrays it is the
residual, evaluated on jets it also gives its derivatives: the stiffness K = ∂R/∂q,
∂R/∂λ, ∂R/∂θ, the damping C = ∂R/∂q̇ and the mass M = ∂R/∂q̈ in one pass, for a batch of
operating points at once.

Layout. A value is an array of the plain residual's layout, ``(batch, G)`` (or anything
that broadcasts to it, e.g. ``(batch, 1)``), or None for an exact zero. Each derivative
*block* (``"qv"``, ``"qw"``, ``"qf"``: the lag, flap and torsion coordinates; ``"lam"``,
``"th"``; ``"dv"``, ``"dw"``, ``"df"``: their rates; ``"av"``, ``"aw"``, ``"af"``: their
accelerations; ``"lamd"``: the inflow's rate) is an array ``(batch or 1, D, G)``: D
directions of the block at each node.
A block a field does not depend on is absent, so a rate field about q̇ = 0 has value None
and only its own block, and the product of two rate fields has neither value nor blocks:
the second-order terms in the rates drop out exactly, with no arithmetic.

A plain ndarray operand with two dimensions is read in the value layout (a per-point
constant ``(batch, 1)`` or a field ``(batch, G)``) and is broadcast over the D axis of the
blocks; one with fewer dimensions (a ``(G,)`` field or a scalar) broadcasts as it is.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Jet", "ZERO", "sin_cos", "integrals", "zeros_like"]


def _spread(array):
    """An operand of the value layout, broadcastable against the (batch, D, G) blocks."""
    if isinstance(array, np.ndarray) and array.ndim == 2:
        return array[:, None, :]
    return array


def _factor(value, width):
    """``value`` as the factor of a derivative block of ``width`` directions
    (batch or 1, D, G): a field's value (batch, G) repeated over the D directions (numpy
    multiplies two arrays of one shape about twice as fast as it broadcasts a
    (batch, 1, G) over D; the products are the same, element by element); any other
    operand spread (:func:`_spread`)."""
    if type(value) is np.ndarray and value.ndim == 2 and width > 1 and value.shape[1] > 1:
        return value[:, None, :].repeat(width, axis=1)
    return _spread(value)


def _kept_factor(kept, value, width):
    """:func:`_factor` of ``value`` for ``width`` directions, made once per width and kept
    in the dict ``kept`` (a jet's own, :meth:`Jet._kept`, or one call's)."""
    factor = kept.get(width)
    if factor is None:
        factor = kept[width] = _factor(value, width)
    return factor


def _scaled(blocks, value, kept=None, *, divide=False, factor_first=False):
    """``{key: a * factor}`` for the blocks ``a`` of ``blocks``, the factor
    :func:`_kept_factor` of ``value``; ``a / factor`` with ``divide``; ``factor * a`` with
    ``factor_first`` (a complex product is not symmetric in its operands to the bit:
    numpy's complex multiply uses fused multiply-adds)."""
    kept = {} if kept is None else kept
    out = {}
    for key, a in blocks.items():
        factor = _kept_factor(kept, value, a.shape[1])
        out[key] = a / factor if divide else factor * a if factor_first else a * factor
    return out


def _rmat(array, matrix):
    """``array @ matrix`` over the last axis, as one 2-D product (a complex array of a
    complex-stepped pass as two real ones: numpy's complex-by-real product is not BLAS's)."""
    if array.dtype.kind == "c":
        return _rmat(array.real, matrix) + 1j * _rmat(array.imag, matrix)
    shape = array.shape
    return (array.reshape(-1, shape[-1]) @ matrix).reshape(shape[:-1] + (matrix.shape[1],))


class Jet:
    """A field and its first derivatives in named blocks of directions.

    Parameters
    ----------
    value : ndarray or None
        The value, in the plain layout (batch, G); None for an exact zero.
    blocks : dict
        Block name -> derivative array (batch or 1, D, G).
    """

    __slots__ = ("value", "blocks", "_wide")
    __array_ufunc__ = None  # ndarray (op) Jet -> the Jet's reflected operator

    def __init__(self, value, blocks):
        self.value = value
        self.blocks = blocks
        self._wide = None

    def _kept(self):
        """The dict of the value's factors (:func:`_factor`) by number of directions D,
        made on first use and kept on the jet (a jet is never changed once made)."""
        kept = self._wide
        if kept is None:
            kept = self._wide = {}
        return kept

    # ------------------------------------------------------------------ arithmetic
    # A pass makes about a thousand block operations, and at 16-64 points their Python
    # costs as much as their numbers: the loops look each factor up in a dict by D, one
    # call per block (:func:`_kept_factor`), and name each block once.
    def __add__(self, other):
        if isinstance(other, Jet):
            if other.value is None:
                value = self.value
            elif self.value is None:
                value = other.value
            else:
                value = self.value + other.value
            blocks = dict(self.blocks)
            for key, b in other.blocks.items():
                a = blocks.get(key)
                blocks[key] = b if a is None else a + b
            return Jet(value, blocks)
        if isinstance(other, float) and other == 0.0:
            return self
        return Jet(other if self.value is None else self.value + other, self.blocks)

    __radd__ = __add__

    def __neg__(self):
        return Jet(None if self.value is None else -self.value,
                   {key: -a for key, a in self.blocks.items()})

    def __sub__(self, other):
        if isinstance(other, Jet):
            if other.value is None:
                value = self.value
            elif self.value is None:
                value = -other.value
            else:
                value = self.value - other.value
            blocks = dict(self.blocks)
            for key, b in other.blocks.items():
                a = blocks.get(key)
                blocks[key] = -b if a is None else a - b
            return Jet(value, blocks)
        if isinstance(other, float) and other == 0.0:
            return self
        return Jet(-other if self.value is None else self.value - other, self.blocks)

    def __rsub__(self, other):  # other - self, other not a jet
        blocks = {key: -a for key, a in self.blocks.items()}
        return Jet(other if self.value is None else other - self.value, blocks)

    def __mul__(self, other):
        if isinstance(other, Jet):
            value, other_value = self.value, other.value
            if value is None or other_value is None:  # a * ov alone, or sv * b alone
                if other_value is not None:
                    return Jet(None, _scaled(self.blocks, other_value, other._kept()))
                if value is not None:
                    return Jet(None, _scaled(other.blocks, value, self._kept(),
                                             factor_first=True))
                return ZERO
            # a * ov + sv * b, a block of both made and summed before the next (its
            # arrays still in the cache), in place in the call's own a * ov.
            kept, other_kept, other_blocks = self._kept(), other._kept(), other.blocks
            blocks = {}
            for key, a in self.blocks.items():
                product = a * _kept_factor(other_kept, other_value, a.shape[1])
                b = other_blocks.get(key)
                if b is not None:
                    term = _kept_factor(kept, value, b.shape[1]) * b
                    if term.shape == product.shape and term.dtype == product.dtype:
                        product += term
                    else:
                        product = product + term
                blocks[key] = product
            for key, b in other_blocks.items():
                if key not in blocks:
                    blocks[key] = _kept_factor(kept, value, b.shape[1]) * b
            return Jet(value * other_value, blocks)
        if isinstance(other, float):
            if other == 0.0:
                return ZERO
            if other == 1.0:
                return self
        return Jet(None if self.value is None else self.value * other,
                   _scaled(self.blocks, other))

    # other * self, other not a jet, as self * other: real products commute exactly (a
    # complex one is not symmetric to the bit, :func:`_scaled`; the seeded pass's own order)
    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, Jet):
            kept = other._kept()
            blocks = _scaled(self.blocks, other.value, kept, divide=True)
            if self.value is None:
                return Jet(None, blocks)
            value, kept_value = self.value / other.value, {}
            for key, b in other.blocks.items():
                width = b.shape[1]
                term = (_kept_factor(kept_value, value, width) * b) \
                    / _kept_factor(kept, other.value, width)
                a = blocks.get(key)
                if a is None:
                    blocks[key] = np.negative(term, out=term)
                elif term.shape == a.shape and term.dtype == a.dtype:
                    a -= term  # a is this call's own a / ov: a − term, in place
                else:
                    blocks[key] = a - term
            return Jet(value, blocks)
        return Jet(None if self.value is None else self.value / other,
                   _scaled(self.blocks, other, divide=True))

    def __rtruediv__(self, other):  # other / self, other not a jet
        value = other / self.value
        return Jet(value, _scaled(self.blocks, -value / self.value))

    # ------------------------------------------------------------------ functions
    def integral(self, matrix):
        """``self @ matrix`` along the node axis (a quadrature or an integral operator)."""
        value = None if self.value is None else self.value @ matrix
        return Jet(value, {key: _rmat(a, matrix) for key, a in self.blocks.items()})

    def sin_cos(self):
        """(sin, cos) of the jet."""
        angle = np.zeros((1, 1)) if self.value is None else self.value
        s, c = np.sin(angle), np.cos(angle)
        # a * (−sin) is −(a * sin) exactly (IEEE products are symmetric in sign): one
        # product per block instead of a product and a negation.
        return Jet(s, _scaled(self.blocks, c)), Jet(c, _scaled(self.blocks, -s))

    def block(self, key, batch, width):
        """The derivative block ``key`` as a (batch, D, G) array; zeros (D = width) if absent."""
        a = self.blocks.get(key)
        if a is None:
            return np.zeros((batch, width, self.width))
        return np.broadcast_to(a, (batch,) + a.shape[1:])

    @property
    def width(self):
        """Number of nodes (or rows) G of the field."""
        if self.value is not None:
            return self.value.shape[-1]
        return next(iter(self.blocks.values())).shape[-1]


ZERO = Jet(None, {})
"""The exact zero jet."""


def sin_cos(angle):
    """sin and cos of a plain (real or complex) array or a jet.

    numpy's complex sine is several times slower than the real one; for z = a + ib,
    sin z = sin a cosh b + i cos a sinh b and cos z = cos a cosh b - i sin a sinh b exactly.
    """
    if isinstance(angle, Jet):
        return angle.sin_cos()
    if not np.iscomplexobj(angle):
        return np.sin(angle), np.cos(angle)
    a, b = angle.real, angle.imag
    sa, ca = np.sin(a), np.cos(a)
    cb, sb = np.cosh(b), np.sinh(b)
    return sa * cb + 1j * (ca * sb), ca * cb - 1j * (sa * sb)


def times(array, matrix):
    """``array @ matrix`` for a real matrix: a jet's integral, a complex array as two real
    products."""
    if isinstance(array, Jet):
        return array.integral(matrix)
    if not (isinstance(array, np.ndarray) and array.ndim >= 2):  # (np.atleast_2d's test)
        array = np.atleast_2d(array)
    if array.dtype.kind != "c":  # np.iscomplexobj, without its cost on the hot path
        return array @ matrix
    rows = array.shape[0]
    both = np.concatenate([array.real, array.imag], axis=0) @ matrix
    return both[:rows] + 1j * both[rows:]


def integrals(arrays, matrix):
    """``[a @ matrix for a in arrays]``; plain arrays (which may differ in rows) as one
    product, jets one by one."""
    if any(isinstance(a, Jet) for a in arrays):
        return [times(a, matrix) for a in arrays]
    rows = [a.shape[0] for a in arrays]
    if any(a.dtype.kind == "c" for a in arrays):
        stacked = np.concatenate([a.real for a in arrays] + [np.imag(a) for a in arrays])
        product = stacked @ matrix
        half = sum(rows)
        product = product[:half] + 1j * product[half:]
    else:
        product = np.concatenate(arrays) @ matrix
    out, start = [], 0
    for r in rows:
        out.append(product[start:start + r])
        start += r
    return out


def zeros_like(value):
    """An exact zero of the kind of ``value`` (the zero jet for a jet)."""
    if isinstance(value, Jet):
        return ZERO
    return np.zeros_like(value)

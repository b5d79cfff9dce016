"""BModes decks of the tests' own making: a main file and a section-property file in the
layout pyBModes ships (values before their labels, a 13-column section table).

:func:`write_deck` writes a blade deck from hingeless's SI columns (the inverse of the
conventions of :mod:`hingeless.model.bmodes`), so that a converted case can be compared with
the case the columns came from, and the same deck run through pyBModes.
"""

from __future__ import annotations

import math
from pathlib import Path

MAIN = """==========================   Main Input File   ==========================
{title}

--------- General parameters ---------------------------------------------------------------------
true      Echo        Echo input file contents to *.echo file if true.
{beam_type}         beam_type   1: blade, 2: tower (-)
{rpm!r}       rot_rpm:    rotor speed (rpm)
{rpm_mult!r}       rpm_mult:   rotor speed multiplicative factor (-)
{radius!r}      radius:     blade tip radius (m)
{hub!r}       hub_rad:    hub radius (m)
{precone!r}        precone:    built-in precone angle (deg)
{pitch!r}        bl_thp:     blade pitch setting (deg)
{hub_conn}         hub_conn:   1 = cantilevered root
20        modepr:     number of modes to be printed (-)
t         TabDelim    (true: tab-delimited output tables)
f         mid_node_tw  (false: no mid-node twist outputs)

--------- Blade-tip or tower-top mass properties --------------------------------------------
{tip_mass!r}        tip_mass    blade-tip mass (kg)
0.        cm_loc      tip-mass c.m. transverse offset (m)
0.        cm_axial    tip-mass c.m. axial offset (m)
0.        ixx_tip     blade lag mass moment of inertia about tip-section x axis (kg-m^2)
0.        iyy_tip     blade flap mass moment of inertia about tip-section y axis (kg-m^2)
0.        izz_tip     torsion mass moment of inertia about tip-section z axis (kg-m^2)
0.        ixy_tip     cross product of inertia about x and y reference axes (kg-m^2)
0.        izx_tip     cross product of inertia about z and x reference axes (kg-m^2)
0.        iyz_tip     cross product of inertia about y and z reference axes (kg-m^2)

--------- Distributed-property identifiers --------------------------------------------------------
1         id_mat:     material_type [1: isotropic]
'{sections}' sec_props_file   name of beam section properties file (-)

Property scaling factors..............................
{mass_mult!r}       sec_mass_mult:   mass density multiplier (-)
1.0       flp_iner_mult:   blade flap inertia multiplier (-)
1.0       lag_iner_mult:   blade lag inertia multiplier (-)
1.0       flp_stff_mult:   blade flap bending stiffness multiplier (-)
1.0       edge_stff_mult:  blade lag bending stiffness multiplier (-)
1.0       tor_stff_mult:   torsion stiffness multiplier (-)
1.0       axial_stff_mult: axial stiffness multiplier (-)
1.0       cg_offst_mult:   cg offset multiplier (-)
1.0       sc_offst_mult:   shear center multiplier (-)
1.0       tc_offst_mult:   tension center multiplier (-)

--------- Finite element discretization --------------------------------------------------
{elements}        nselt:     number of beam elements (-)
Distance of element boundary nodes from blade root (normalized wrt blade length), el_loc()
{boundaries}

END of Main Input File Data *********************************************************************
"""

HEADER = ("sec_loc  str_tw  tw_iner   mass_den  flp_iner  edge_iner  flp_stff   edge_stff   "
          "tor_stff   axial_stff  cg_offst  sc_offst tc_offst")
UNITS = ("(-)      (deg)   (deg)     (kg/m)    (kg-m)    (kg-m)     (Nm^2)     (Nm^2)      "
         "(Nm^2)     (N)         (m)       (m)      (m)")


def deck_rows(columns: dict, radius: float, hub: float) -> list[list[float]]:
    """The 13 BModes columns per station of hingeless SI columns (``r``, ``mass``, the
    stiffnesses, the principal mass radii, optional ``twist`` and ``cg_offset``)."""
    rows = []
    count = len(columns["r"])
    for k in range(count):
        m = columns["mass"][k]
        twist = -math.degrees(columns.get("twist", [0.0] * count)[k])
        rows.append([(columns["r"][k] - hub) / (radius - hub), twist, twist, m,
                     m * columns["mass_radius_flap"][k] ** 2,
                     m * columns["mass_radius_lag"][k] ** 2, columns["flap_stiffness"][k],
                     columns["lag_stiffness"][k], columns["torsion_stiffness"][k], 1e16,
                     -columns.get("cg_offset", [0.0] * count)[k], 0.0, 0.0])
    rows[0][0], rows[-1][0] = 0.0, 1.0
    return rows


def write_deck(folder: Path, columns: dict, *, radius: float, rpm: float, hub: float = 0.0,
               precone: float = 0.0, name: str = "deck", elements: int = 20,
               rows: list[list[float]] | None = None, **main) -> Path:
    """Write ``<name>.bmi`` and ``<name>_sec_props.dat`` into ``folder``; return the
    main file. ``rows`` replaces the section rows; ``main`` overrides main-file values
    (``beam_type``, ``hub_conn``, ``tip_mass``, ``rpm_mult``, ``pitch``, ``mass_mult``)."""
    rows = deck_rows(columns, radius, hub) if rows is None else rows
    sections = f"{name}_sec_props.dat"
    lines = [f"{name} section properties", f"{len(rows)}         n_secs:     number of "
             "stations at which properties are specified (-)", "", HEADER, UNITS]
    lines += ["  ".join(repr(float(v)) for v in row) for row in rows]
    (folder / sections).write_text("\n".join(lines) + "\n", encoding="latin-1")
    values = dict(title=f"{name}: a deck of the tests' own making", beam_type=1, rpm=rpm,
                  rpm_mult=1.0, radius=radius, hub=hub, precone=precone, pitch=0.0,
                  hub_conn=1, tip_mass=0.0, sections=sections, mass_mult=1.0,
                  elements=elements,
                  boundaries=" ".join(f"{k / elements:.6f}" for k in range(elements + 1)))
    values.update(main)
    path = folder / f"{name}.bmi"
    path.write_text(MAIN.format(**values), encoding="latin-1")
    return path

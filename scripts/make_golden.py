"""Regenerate tests/data/golden.json: results of the solver pinned against itself.

Golden values catch unintended changes of the numbers; they are not a reference (the
references are in the other tests). Regenerate only after a reviewed change of the model,
and say in the commit which numbers moved and why:

    .venv/bin/python scripts/make_golden.py
"""

import json
from pathlib import Path

import hingeless as h

CASES = {
    "greenberg-R0": {"coupling": 0.0},
    "greenberg-R0-compliance": {"coupling": 0.0, "coupling_model": "compliance"},
    "quasi-steady-R1": {"aero": "quasi-steady"},
    "quasi-steady-R0": {"aero": "quasi-steady", "coupling": 0.0},
    "quasi-steady-R0-compliance": {"aero": "quasi-steady", "coupling": 0.0,
                                   "coupling_model": "compliance"},
    "steady-R1": {"aero": "steady"},
    "steady-R1-band": {"aero": "steady"},
    "greenberg-precone": {"precone": 0.05, "kappa": 0.0018},
}
#: Critical-pitch filters of some cases: the steady model's torsion roots above 10/rev are
#: unstable at θ = 0 (θ_crit = 0); below 10/rev its flap–torsion crossing remains.
FILTERS = {"steady-R1-band": {"band": [0.0, 10.0]}}


def main():
    out = {"package": h.__version__, "critical_pitch": {}, "stability_0.2": {}}
    for name, settings in CASES.items():
        filters = FILTERS.get(name, {})
        cp = h.critical_pitch("seed-eq15", **settings, **filters)
        out["critical_pitch"][name] = {"settings": settings, **cp.to_dict()}
        if filters:
            out["critical_pitch"][name]["filters"] = filters
        st = h.stability_at("seed-eq15", 0.2, **settings)
        out["stability_0.2"][name] = {
            "settings": settings,
            "tip": st.equilibrium.tip(),
            "inflow": st.equilibrium.inflow,
            "roots": [[r.real, r.imag] for r in st.by_frequency()[:8]],
        }
    path = Path(__file__).resolve().parents[1] / "tests" / "data" / "golden.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()

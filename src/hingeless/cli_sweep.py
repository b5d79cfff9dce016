"""Command-line command of parameter sweeps and stability maps (``sweep``); it registers on
:data:`hingeless.cli.app` when this module is imported."""

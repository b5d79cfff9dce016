"""Command-line commands of the time response and the seed-study report (``simulate``,
``report``); they register on :data:`hingeless.cli.app` when this module is imported."""

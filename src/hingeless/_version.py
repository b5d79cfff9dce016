"""The version of hingeless, in one place: the package (``hingeless.__version__``), the
command line (``--version``), the files the library writes and the build
(``pyproject.toml`` reads it) take it from here."""

__version__ = "0.2.0"

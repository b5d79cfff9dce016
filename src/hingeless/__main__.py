"""``python -m hingeless``: the command line."""

from hingeless.cli import main

main()
